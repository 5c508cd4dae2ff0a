// File: eval/protocol.h
//
// The standard Human3.6M motion-prediction test (protocol.md 2-4): for each action, the 8
// SRNN windows of subject 5 at 25 fps (even frames), 50 observed frames given to the
// predictor, 100 future frames scored with the Euler-angle error, averaged over windows.
// An action whose subject-5 files are missing is kept as a named gap, never dropped.
//
//   TestSet test = load_test_set(dataset, {"walking"}, progress);
//   ActionResult r = evaluate_action(zero_velocity, test.actions[0]);
//   r.mean_errors[horizon_frame(80)];   // 0.39363 for zero-velocity walking
#pragma once

#include <array>
#include <string>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/test_windows.h"
#include "erd/eval/predictor.h"

namespace erd::eval {

inline constexpr double kFrameMs = 40.0;  // 25 fps
inline constexpr std::array<int, 6> kStandardHorizonsMs = {80, 160, 320, 400, 560, 1000};
// The ERD paper's Table 1 horizons: 80 .. 560 ms every 80 ms.
inline constexpr std::array<int, 7> kTable1HorizonsMs = {80, 160, 240, 320, 400, 480, 560};

// Future-frame index (0-based) of a horizon: h ms lies (t + 1) * 40 ms after the last
// observed frame, so 80 ms is t = 1. Throws kInvalidArgument unless h is a multiple of 40
// within the scored 100 frames.
Index horizon_frame(int ms);

struct TestAction {
  std::string action;
  std::vector<std::string> missing;       // files whose absence makes it untestable
  std::array<Frames, 2> sequences;        // sub-actions 1, 2 at 25 fps, raw 99 dims
  std::vector<data::TestWindow> windows;  // empty when not testable
  bool testable() const { return missing.empty(); }
};

struct TestSet {
  std::vector<TestAction> actions;
};

TestSet load_test_set(const data::H36mDataset& dataset, const std::vector<std::string>& actions,
                      ProgressSink& progress);

struct ActionResult {
  std::string action;
  std::vector<std::string> missing;                // non-empty: a gap, no errors
  std::vector<std::vector<double>> window_errors;  // [8][100] e_i(t)
  std::vector<double> mean_errors;                 // [100] E(t), mean over windows
  bool testable() const { return missing.empty(); }
  // Mean over windows of the cumulative error up to `frames` frames (Table 1 reading).
  double mean_cumulative(Index frames) const;
  // The same over the 80 ms grid only: frames 2, 4, ..., 2 * grid_points (1-based).
  double mean_cumulative_grid(Index grid_points) const;
};

ActionResult evaluate_action(const Predictor& predictor, const TestAction& action);
std::vector<ActionResult> evaluate(const Predictor& predictor, const TestSet& test,
                                   ProgressSink& progress);

}  // namespace erd::eval
