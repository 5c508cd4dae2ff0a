// File: eval/protocol.h
//
// The Human3.6M motion-prediction test (docs/spec/protocol.md 2-4): for each action, windows of
// subject 5 at 25 fps (even frames), 50 observed frames given to the predictor, 100 future
// frames scored, errors averaged over windows. The standard is the 8 SRNN windows scored
// with the Euler-angle error; TestProtocol also selects the 256-window or every-window
// sampler (data/test_windows.h) and the MPJPE (eval/mpjpe.h). An action whose subject-5
// files are missing is kept as a named gap, never dropped.
//
//   TestSet test = load_test_set(dataset, {"walking"}, progress);   // srnn8, Euler
//   ActionResult r = evaluate_action(zero_velocity, test.actions[0]);
//   r.mean_errors[horizon_frame(80)];   // 0.39363 for zero-velocity walking
#pragma once

#include <array>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/test_windows.h"
#include "erd/data/training_set.h"
#include "erd/eval/predictor.h"
#include "erd/io/motion_store.h"

namespace erd::eval {

inline constexpr double kFrameMs = 40.0;  // 25 fps
inline constexpr std::array<int, 6> kStandardHorizonsMs = {80, 160, 320, 400, 560, 1000};
// The ERD paper's Table 1 horizons: 80 .. 560 ms every 80 ms.
inline constexpr std::array<int, 7> kTable1HorizonsMs = {80, 160, 240, 320, 400, 480, 560};

// Future-frame index (0-based) of a horizon: h ms lies (t + 1) * 40 ms after the last
// observed frame, so 80 ms is t = 1. Throws kInvalidArgument unless h is a multiple of 40
// within the scored 100 frames.
Index horizon_frame(int ms);

// kStore: the held-out streams of a data set made by `erd dataset` (load_store_test_set);
// chosen by `erd eval --store`, not by name. kHoldout: the held-out tails of the Human3.6M
// training files (holdout_test_set; erd train --holdout, erd eval --holdout).
enum class WindowProtocol { kSrnn8, kW256, kAll, kStore, kHoldout };
// kMpjpe: the literature's 32-joint form; kMpjpe22: the mean over the 22 predicted joints
// (eval/mpjpe.h).
enum class Metric { kEuler, kMpjpe, kMpjpe22 };

struct TestProtocol {
  WindowProtocol windows = WindowProtocol::kSrnn8;
  Index stride = 10;  // kAll, kStore, kHoldout: frames between consecutive starts
  Metric metric = Metric::kEuler;
};

// "srnn8", "w256", "all"; "euler", "mpjpe", "mpjpe22". parse_* throw kInvalidArgument naming the
// choices.
std::string window_protocol_name(WindowProtocol p);
WindowProtocol parse_window_protocol(const std::string& name);
std::string metric_name(Metric m);
Metric parse_metric(const std::string& name);
// One sentence for report headers, e.g. "Euler-angle error (radians), standard protocol
// (srnn8): subject 5, 8 windows per action, 50 observed frames at 25 fps."
std::string describe(const TestProtocol& p);

struct TestAction {
  std::string action;
  std::vector<std::string> missing;       // files whose absence makes it untestable
  std::array<Frames, 2> sequences;        // sub-actions 1, 2 at 25 fps, raw 99 dims
  std::vector<data::TestWindow> windows;  // empty when not testable
  bool testable() const { return missing.empty(); }
};

struct TestSet {
  TestProtocol protocol;
  std::vector<TestAction> actions;
};

TestSet load_test_set(const data::H36mDataset& dataset, const std::vector<std::string>& actions,
                      ProgressSink& progress, const TestProtocol& protocol = {});

// The held-out streams of a motion store (io/motion_store.h) as a test set: one entry per
// stream (named after it), windows of 50 observed and 100 future frames starting every
// `stride` frames from frame 0; streams shorter than 150 frames are left out and listed in
// `left_out`. The store must be at 25 fps (kInvalidArgument otherwise), the rate the
// horizons are defined at. Its test streams are read into memory.
TestSet load_store_test_set(const io::MotionStore& store, Index stride,
                            std::vector<std::string>* left_out = nullptr);

// The held-out tails of a training set (data/training_set.h) as a test set: one entry per
// action, in the order the tails come, whose windows of 50 observed and 100 future frames
// start every `stride` frames inside each tail (the tails are concatenated into one
// sequence, and no window crosses from one into the next). kInvalidArgument when a tail is
// shorter than 150 frames.
TestSet holdout_test_set(const std::vector<data::HeldOut>& tails, Index stride);
// The stride erd train validates its held-out tails with (and erd eval --holdout scores them
// with): a 150-frame tail gives one window, 250 frames three.
inline constexpr Index kHoldoutStride = 50;

struct ActionResult {
  std::string action;
  std::vector<std::string> missing;                // non-empty: a gap, no errors
  std::vector<std::vector<double>> window_errors;  // [windows][100] e_i(t)
  std::vector<double> mean_errors;                 // [100] E(t), mean over windows
  // Euler metric only (empty for MPJPE): the sum over the windows of EulerErrors::joint_sq
  // (eval/euler_error.h), [100 * joints], the split of e_i(t)^2 over the joints.
  std::vector<double> joint_sq_sums;
  Index joints = 0;
  bool testable() const { return missing.empty(); }
  // Mean over windows of the cumulative error up to `frames` frames (Table 1 reading).
  double mean_cumulative(Index frames) const;
  // The same over the 80 ms grid only: frames 2, 4, ..., 2 * grid_points (1-based).
  double mean_cumulative_grid(Index grid_points) const;
};

// `on_window` (optional) is called after each scored window, for progress.
ActionResult evaluate_action(const Predictor& predictor, const TestAction& action,
                             Metric metric = Metric::kEuler,
                             const std::function<void()>& on_window = {});
// Scored with test.protocol.metric; progress counts windows.
std::vector<ActionResult> evaluate(const Predictor& predictor, const TestSet& test,
                                   ProgressSink& progress);
// One prediction per window scored with every metric (test.protocol.metric is ignored):
// result[m][a] for metrics[m] and test.actions[a]. With a `batch` predictor the windows of
// an action are predicted kEvalBatch at a time (and handed to MPI ranks in those groups, so
// the numbers do not depend on the number of ranks).
inline constexpr Index kEvalBatch = 32;
std::vector<std::vector<ActionResult>> evaluate_metrics(const Predictor& predictor,
                                                        const TestSet& test,
                                                        std::span<const Metric> metrics,
                                                        ProgressSink& progress,
                                                        const BatchPredictor& batch = {});

}  // namespace erd::eval
