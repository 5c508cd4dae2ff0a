// File: eval/recorded_predictions.h
//
// Another program's predictions for the Human3.6M test windows, scored by the code that
// scores erd's own models (`erd windows` hands out the windows, `erd score` scores what came
// back; issue 38). The exchange format is numpy's .npz (io/npy.h), one array per testable
// action, named after it ("walking"), the windows in the order list_windows gives them:
//
// - Windows: the testable actions in the order asked for, each one's windows in its
//   protocol's order (data/test_windows.h: srnn8 and w256 alternate sub-action 1 and 2,
//   `all` lists sub-action 1 then 2). Frames are 0-based 25 fps frames of subject 5's
//   sub-action file after the even-frame subsampling (docs/spec/motion_data.md 2); the 100 scored
//   frames start at `first_predicted`.
// - Prefixes (erd windows --prefixes): float32 [windows, observe, 99], the frames
//   first_predicted - observe .. first_predicted - 1 as the data set holds them: raw exp
//   maps, dims 0-2 the root position, 3-5 the root rotation, then 3 per joint
//   (docs/spec/motion_data.md 1). With observe = 50 they are exactly what erd eval gives its
//   predictors.
// - Predictions (erd score --predictions): float32 or float64 [windows, F, 99], the frames
//   first_predicted .. first_predicted + F - 1 in the same layout, F from the frames the
//   report reads (frames_read) to 100. float64 values are rounded to float32, the precision
//   erd scores its own predictions in. The metrics ignore the root dims 0-5
//   (docs/spec/motion_data.md 3), which may hold any finite value.
// - Or 3-D positions, as the position models of the literature predict them: float32 or
//   float64 [windows, F, 32, 3] (or [windows, F, 96]), the 32 joints of the Human3.6M
//   skeleton in its order, in mm, in the frame forward kinematics puts them with the root's
//   translation and rotation zeroed (the literature's p3d; docs/spec/mpjpe.md). Scored with
//   mpjpe or mpjpe22 only: the fixed and duplicated joints are filled as the literature's
//   code fills them, so only the 22 predicted joints' values matter.
//
//   RecordedPredictions recorded(test, io::read_npz("p.npz"), "p.npz", frames_read(...));
//   auto per_metric = evaluate_metrics(recorded.predictor(), test, metrics, progress);
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "erd/eval/predictor.h"
#include "erd/eval/protocol.h"
#include "erd/io/npy.h"

namespace erd::eval {

struct WindowListing {
  std::string action;
  Index window = 0;  // its index among the action's windows
  int subaction = 1;
  Index first_observed = 0;   // first_predicted - observe
  Index first_predicted = 0;  // the window's start + 50
};

// Every window of the testable actions of `test`; observe >= 1. kInvalidArgument when a
// window has fewer than `observe` frames before its first predicted one.
std::vector<WindowListing> list_windows(const TestSet& test, Index observe);
// The listing as erd windows writes it (docs/cli.md, "erd windows"): CSV (one row per window,
// after `provenance` as "# " lines), or one JSON document with the protocol, the frame counts
// and each action's windows (an untestable action named with what it misses instead).
std::string listing_csv(const std::vector<WindowListing>& windows,
                        const std::vector<std::string>& provenance);
std::string listing_json(const TestSet& test, const std::vector<WindowListing>& windows,
                         Index observe, const std::vector<std::string>& provenance);
// The observed frames of every window, one float32 array per testable action (the layout
// above).
std::vector<io::NpzMember> prefix_arrays(const TestSet& test, Index observe);

// The predicted frames the report of these metrics and horizons reads: the largest horizon's
// frame, and 14 frames (560 ms) where the ERD paper's Table 1 readings of walking are printed
// (standard windows, Euler error).
Index frames_read(const TestSet& test, std::span<const Metric> metrics,
                  std::span<const int> horizons_ms);

class RecordedPredictions {
 public:
  // Checks `arrays` against the testable actions of `test` (which must outlive this and its
  // predictors) and throws, naming `source`, the action and, for values, the window, its
  // sub-action and first predicted frame, the frame and the dim: kNotFound for a missing
  // action, kParse for an array that is not named after a Human3.6M action, kShape for a
  // shape other than [windows, F, 99] with min_frames <= F <= 100, kNumeric for NaN or
  // infinity. Arrays of actions that are not scored (not asked for, or untestable) are kept
  // out and named by ignored().
  RecordedPredictions(const TestSet& test, std::vector<io::NpzMember> arrays,
                      const std::string& source, Index min_frames);

  Index frames() const { return frames_; }
  // Whether the arrays hold 3-D positions (else exp maps).
  bool positions() const { return positions_; }
  const std::vector<std::string>& ignored() const { return ignored_; }

  // The predictions as a Predictor: the window is found by its observed frames, and its F
  // frames come back, followed (up to the 100 the evaluation asks for) by copies of the last
  // one, which no report reads (frames_read). Windows with identical observed frames (w256
  // draws some starts twice) get their predictions in window order, the order in which
  // evaluate_metrics asks in a single process; throws kInternal for frames of no window.
  Predictor predictor() const;

  // Positions only: every window scored against the forward kinematics of its true future
  // frames, result[m][a] as evaluate_metrics gives it; kInvalidArgument for the Euler metric.
  std::vector<std::vector<ActionResult>> score_positions(std::span<const Metric> metrics) const;

 private:
  struct Lookup;
  Index frames_ = 0;
  bool positions_ = false;
  std::vector<std::string> ignored_;
  std::shared_ptr<Lookup> lookup_;
};

}  // namespace erd::eval
