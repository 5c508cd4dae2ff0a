// File: train/video_eval.h
//
// The methods of `erd video-eval` run over the rendered clips of one subject (ERD paper
// section 4.2, Figures 4-5; docs/spec/video.md 1.5, 6, 7.2): every method's 14 joints in
// image pixels for each frame scored, beside the truth of that frame. The scoring itself
// (PCK, Figure 5's left/right counts, the bootstrap, the report) is eval's
// (eval/video_eval.h), which train/ may not use (docs/style.md 1): the frames come out
// through a VideoFrameSink, and the caller that may join both (the CLI) feeds them to eval.
//
// The clips are --clip consecutive 25 fps frames, one every --clip-every frames of each
// sequence and camera. Labelling scores the frame seen: PF (the detector's highest cell),
// VITERBI (the PF's maps smoothed over the clip), the video ERDs (each run causally from the
// clip's first frame, its state reset per clip) and the Oracle (the true cell's centre, the
// bound of the 12 x 12 grid). Forecasting scores the frame 400 ms (10 frames) later on the
// grid of the box of the frame seen: the ERDs, NM (the PF's detection copied ahead), OF (the
// Farneback flow at the detection from the frame before, times 10, snapped to the cell, or
// not: OF-continuous; OF-exact-flow: the joint's exact motion instead of the flow), NM-exact
// and CV-exact (the true joints at t, and extrapolated from t - 1 and t), and the Oracle.
//
//   VideoEvaluation run(dataset, options, progress);
//   run.run(sink, progress);  // sink.next_clip(), then sink.add(frame) for each frame
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/progress.h"
#include "erd/core/types.h"
#include "erd/data/h36m.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_data.h"
#include "erd/train/video_erd_training.h"
#include "erd/video/render_options.h"
#include "erd/video/targets.h"

namespace erd::train {

// Frames between the frame seen and the frame a forecaster predicts: 400 ms at 25 fps.
inline constexpr Index kVideoForecastAhead = 10;

struct VideoEvalOptions {
  int subject = 5;  // 5 reports; a training subject tunes viterbi_lambda
  std::vector<std::string> actions;
  std::uint64_t seed = 1;  // of the looks, rooms and noise of the crops
  video::RenderOptions render;
  Index clip = 50;         // consecutive 25 fps frames scored together (VITERBI's horizon)
  Index clip_every = 500;  // 25 fps frames between clip starts
  Index batch = 32;        // crops per forward pass of the PF
  double viterbi_lambda = 0.5;
  bool forecast = false;               // score frame t + 10 instead of frame t
  std::string pf;                      // a PF file (PF, VITERBI, NM, OF); empty: none
  std::vector<std::string> erds;       // video ERD files: labellers, or forecasters
  std::vector<std::string> erd_names;  // their method names; empty: ERD, ERD-2, ...
};

// One frame scored.
struct VideoScoredFrame {
  Index clip = 0, frame = 0;           // the clip's number and the frame's within it
  std::vector<Eigen::Vector2d> truth;  // the 14 joints of the frame scored, image pixels
  double normaliser = 0.0;             // its PCK normaliser (pixels)
  // [method][joint], in the order of VideoEvaluation::methods().
  std::vector<std::vector<Eigen::Vector2d>> predicted;
  // The fine crop seen ([3, S, S] in [-0.5, 0.5]; nullptr when no network ran) and its box.
  const float* crop = nullptr;
  Index crop_side = 0;
  video::PersonBox box;
};

// Where the frames go, clip by clip.
class VideoFrameSink {
 public:
  virtual ~VideoFrameSink() = default;
  virtual void next_clip() = 0;  // the frames added from now on belong to a new clip
  virtual void add(const VideoScoredFrame& frame) = 0;
};

class VideoEvaluation {
 public:
  // Places the subject's sequences and reads the model files. kInvalidArgument when an ERD's
  // task is not the options' (a forecaster where labellers are scored, say), when the files
  // read crops of different sizes, when erd_names does not name every ERD, or when no
  // sequence holds a clip.
  VideoEvaluation(const data::H36mDataset& dataset, const VideoEvalOptions& options,
                  ProgressSink& progress);

  // The methods in the report's order (above): labelling PF, VITERBI, the ERDs, Oracle;
  // forecasting the ERDs, NM, OF, OF-continuous, OF-exact-flow, NM-exact, CV-exact, Oracle
  // (those of the PF only with a PF file).
  const std::vector<std::string>& methods() const { return methods_; }
  Index pf_method() const { return pf_method_; }            // PF (NM when forecasting); -1: none
  Index viterbi_method() const { return viterbi_method_; }  // -1: none
  const std::vector<Index>& erd_methods() const { return erd_methods_; }
  // What each ERD is compared with besides the other ERDs: PF and VITERBI, or NM and OF.
  const std::vector<Index>& baseline_methods() const { return baseline_methods_; }

  Index clips() const { return static_cast<Index>(clips_.size()); }
  Index sequences() const { return test_.sequences(); }

  // Renders every clip, runs every method on it and hands its frames to `sink`, in order;
  // `progress` counts the clips.
  void run(VideoFrameSink& sink, ProgressSink& progress);

 private:
  struct Erd {
    std::string name, path;
    VideoErdFile file;
    std::vector<float> maps;
  };
  struct Clip {
    Index sequence, start;
    int camera;
  };

  VideoEvalOptions o_;
  VideoData test_;
  std::optional<PoseFile> pf_;
  std::vector<Erd> erds_;
  Index side_ = 128, grid_ = 12;  // the crop side and the map grid the files read
  std::vector<Clip> clips_;
  std::vector<std::string> methods_;
  Index pf_method_ = -1, viterbi_method_ = -1;
  std::vector<Index> erd_methods_, baseline_methods_;
  Index of_ = -1, of_continuous_ = -1, of_exact_ = -1, nm_exact_ = -1, cv_exact_ = -1, oracle_ = -1;
};

}  // namespace erd::train
