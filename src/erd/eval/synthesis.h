// File: eval/synthesis.h
//
// The long-synthesis report (issue 43; docs/experiments/erd_autocondition.md): many prefixes
// of real motion, each continued by a model for a minute or more, judged against real motion
// of the same action with the checks of eval/long_term.h:
//   - every 2 s window's speed, acceleration and nearest-training-pose distance against the
//     test subject's own motion of the action (its values are the reference, not zero), and
//     the frozen / too-fast / jitter / drift segments named, a continuation "alive" when it
//     has none;
//   - NPSS of the first 4 s against what really followed the prefix;
//   - PSKL of the synthesis, cut into 10 s clips, against the test motion cut the same way.
// The same judgement applied to the real test motion itself (judge_real_motion) says how
// often real motion would break the bounds, so that every threshold has a reference.
//
//   const ActionReference ref = make_action_reference("walking", train_streams, test_streams);
//   std::vector<SynthesisJudgement> js;
//   for (i ...) js.push_back(judge_synthesis(prefixes[i], generated[i], ref));
//   const SynthesisSummary s = summarize_synthesis(js, generated, ref);
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "erd/core/frames.h"
#include "erd/eval/long_term.h"
#include "erd/eval/protocol.h"
#include "erd/io/table.h"

namespace erd::eval {

struct SynthesisOptions {
  double fps = 25.0;
  Index stride = 5;         // every stride-th training frame is a pose of the database
  Index npss_frames = 100;  // NPSS over the first 4 s at 25 fps, as the test windows score
  Index clip_frames = 250;  // PSKL clips: 10 s at 25 fps
  SegmentThresholds thresholds;
};

// The real motion a synthesis of one action is judged against.
struct ActionReference {
  std::string action;
  std::vector<Frames> database;    // the training subjects' motion of the action
  MotionReference stats;           // of the test motion, against the database
  std::vector<Frames> test_clips;  // the test motion in clips of clip_frames (PSKL's truth)
};

// train: the training streams of the action ([n, 99] raw exp maps); test: the test subject's
// (or a held-out subject's) streams of it. Both must be non-empty.
ActionReference make_action_reference(const std::string& action, std::vector<Frames> train,
                                      const std::vector<Frames>& test,
                                      const SynthesisOptions& options = {});

// One prefix a model continues.
struct SynthesisPrefix {
  std::string action;
  std::string label;  // "S5/walking_1 window 0 (frames 1087..1136)"
  Frames observed;    // raw 99 dims at options.fps
  Frames truth;       // what followed in the file, as far as it goes (may be empty)
};

// Ratios to the reference over the 2 s windows of one motion.
struct WindowRatios {
  double speed_min = 0, speed_median = 0, speed_max = 0, acceleration_max = 0, pose_max = 0;
};

// The prefixes of an action's test windows (their 50 observed frames), each with all that
// followed it in its sequence as the truth.
std::vector<SynthesisPrefix> test_window_prefixes(const TestAction& action);
// Prefixes of `observed` frames ending just before each of `starts` in each stream (a start
// too early or too late for a stream is kInvalidArgument naming it), truth to the end.
std::vector<SynthesisPrefix> stream_prefixes(const std::string& action,
                                             const std::vector<Frames>& streams,
                                             const std::vector<std::string>& names,
                                             const std::vector<Index>& starts, Index observed);

struct SynthesisJudgement {
  std::string action, label;
  SegmentReport report;
  WindowRatios ratios;
  double npss = std::numeric_limits<double>::quiet_NaN();  // NaN: too little truth
  bool alive() const { return report.segments.empty(); }
};

// generated: the continuation of prefix.observed, [n, 99] raw.
SynthesisJudgement judge_synthesis(const SynthesisPrefix& prefix, const Frames& generated,
                                   const ActionReference& reference,
                                   const SynthesisOptions& options = {});

// The judgement of real motion: the test streams themselves, each cut into pieces of
// `frames` (the synthesis length; a stream shorter than that is one piece), so that a model
// and the data are judged over the same lengths.
std::vector<SynthesisJudgement> judge_real_motion(const std::vector<Frames>& test, Index frames,
                                                  const ActionReference& reference,
                                                  const SynthesisOptions& options = {});

// Over every continuation of one model and action.
struct SynthesisSummary {
  std::string action;
  Index continuations = 0, alive = 0;
  // Continuations with at least one segment of each kind.
  Index frozen = 0, too_fast = 0, jitter = 0, drift = 0;
  WindowRatios ratios;  // over every 2 s window of every continuation
  // The share of those windows that break a bound: beside the same share of the real motion,
  // how much more often a model leaves the data's range than the data does (real eating and
  // smoking break the bounds too, in still spells and quick reaches).
  double windows_out = 0.0;
  double npss = std::numeric_limits<double>::quiet_NaN();  // mean over those with truth
  PowerSpectrumKl pskl;
  // The median over continuations of each window's speed ratio, by window (window i starts
  // at i * hop): the curve that shows a model slowing down. Continuations of unequal
  // length contribute to the windows they have.
  std::vector<double> speed_by_time;
};

// motions: the judged sequences in the order of `judgements` (cut into clips for PSKL).
SynthesisSummary summarize_synthesis(const std::vector<SynthesisJudgement>& judgements,
                                     const std::vector<Frames>& motions,
                                     const ActionReference& reference,
                                     const SynthesisOptions& options = {});

// "frozen 12.4-60.0 s; jitter 3.0-5.2 s", or "alive".
std::string describe_segments(const SegmentReport& report);

// One row per model and action: the columns of results/generate.md's long-synthesis table.
io::Table summary_table(const std::vector<std::pair<std::string, SynthesisSummary>>& rows);
// One row per continuation (model, action, label, alive, segments, NPSS, speed ratios).
io::Table continuation_table(
    const std::vector<std::pair<std::string, std::vector<SynthesisJudgement>>>& models);
// The speed-against-time curves: time_s, then one column per model and action.
io::Table speed_curve_table(const std::vector<std::pair<std::string, SynthesisSummary>>& rows,
                            const SynthesisOptions& options = {});

}  // namespace erd::eval
