// File: eval/video_eval.h
//
// The scoring and the report of `erd video-eval` (ERD paper section 4.2, Figures 4-5;
// docs/spec/video.md 1.5, 6): every method's PCK curve and per-clip hits (eval/video_scores.h),
// Figure 5's left/right confusions of the per-frame detector (PF), VITERBI and each video ERD,
// how often an ERD fixes a confusion of the PF or adds one, the choice of Figure 5's example
// frames, and the report: Markdown with PCK at 0.1, 0.2 and 0.3 per joint group, the
// left/right tables, the paired-bootstrap differences of every ERD against the baselines and
// the other ERDs, and the whole curves as CSV.
//
// The methods are run elsewhere (train/video_eval.h, which eval may not include:
// docs/style.md 1); a frame comes in as every method's 14 joints and the truth.
//
//   VideoScores scores(methods, true);  // methods: names in the report's order, and roles
//   scores.next_clip();
//   if (scores.add_frame(predicted, truth, normaliser)) { /* draw Figure 5's panels */ }
//   VideoReport r = video_report(scores, info);  // r.text, r.csv
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"
#include "erd/eval/video_scores.h"
#include "erd/io/table.h"

namespace erd::eval {

// Draws of the clips in the paired bootstrap of the report.
inline constexpr Index kVideoBootstrapDraws = 2000;
// Figure 5's example frames, at most.
inline constexpr std::size_t kVideoExamples = 6;

// Figure 8's forecasting examples: the middle frame of each of kVideoExamples clips spread
// evenly over the `clips` of the evaluation (clip k * clips / kVideoExamples, or every clip
// when there are fewer), chosen by position alone, not by how any method did on them.
bool is_forecast_example(Index clip, Index frame, Index clips, Index clip_length);

// The methods of one evaluation, in the report's order, and what each is (-1: absent).
struct VideoMethods {
  std::vector<std::string> names;
  Index pf = -1;            // the per-frame detector (NM when forecasting): Figure 5's reference
  Index viterbi = -1;       // the PF smoothed over the clip
  std::vector<Index> erds;  // the video ERDs; the first one's fixes are Figure 5's examples
  std::vector<Index> baselines;  // every ERD's bootstrap differences, besides the other ERDs
  bool forecast = false;         // the frames scored are 400 ms after the frames seen
};

// How often one event happens among the limb joints scored.
struct Tally {
  Index hits = 0, limb_joints = 0;
  void add(bool hit) {
    hits += hit ? 1 : 0;
    ++limb_joints;
  }
};

class VideoScores {
 public:
  // examples: choose Figure 5's example frames (labelling with a PF and an ERD only).
  explicit VideoScores(VideoMethods methods, bool examples = false);
  void next_clip();  // the frames added from now on belong to a new clip
  // One frame: predicted [method][joint] (image pixels) against the 14 true joints of the frame
  // scored and its normaliser. True when it is one of Figure 5's examples: a frame where the
  // first ERD fixes at least two of the PF's left/right confusions, the first such of its clip,
  // while fewer than kVideoExamples were chosen.
  bool add_frame(const std::vector<std::vector<Eigen::Vector2d>>& predicted,
                 const std::vector<Eigen::Vector2d>& truth, double normaliser);

  const VideoMethods& methods() const { return methods_; }
  const MethodScore& score(Index method) const {
    return scores_.at(static_cast<std::size_t>(method));
  }
  // Figure 5's counts of the PF, VITERBI and the ERDs (zero for the other methods).
  const LeftRightCounts& left_right(Index method) const {
    return left_right_.at(static_cast<std::size_t>(method));
  }
  // Of an ERD's method: the limb joints the PF confuses and it gets right (fixes), and the
  // other way round (adds); counted with a PF only.
  const Tally& fixes(Index method) const { return fixes_.at(static_cast<std::size_t>(method)); }
  const Tally& adds(Index method) const { return adds_.at(static_cast<std::size_t>(method)); }
  Index clips() const { return clips_; }
  std::size_t examples() const { return examples_; }

 private:
  VideoMethods methods_;
  bool choose_examples_;
  std::vector<MethodScore> scores_;
  std::vector<LeftRightCounts> left_right_;
  std::vector<Tally> fixes_, adds_;
  Index clips_ = 0;
  std::size_t examples_ = 0;
  Index last_example_clip_ = -1;
};

// What the report says of the evaluation besides the scores.
struct VideoReportInfo {
  int subject = 5;
  Index sequences = 0, clip = 0, clip_every = 0;  // clip: its frames (25 fps)
  std::uint64_t seed = 1;                         // of the crops, and of the bootstrap
  std::string rendering;                          // the rendering's description; empty: default
  double viterbi_lambda = 0.0;
};

struct VideoReport {
  std::string text;  // Markdown
  io::Table csv;     // method, joints, radius, pck: every curve
};
VideoReport video_report(const VideoScores& scores, const VideoReportInfo& info);

}  // namespace erd::eval
