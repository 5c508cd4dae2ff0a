// File: cli/cmd_video_train.h
//
// `erd video-train`: trains the per-frame detector (PF, the two-scale CNN of models/pose_cnn.h)
// on person crops rendered on the fly from the training subjects' mocap (train/video_data.h),
// and the video ERD labeller and forecaster (models/video_erd.h, train/video_erd_training.h)
// on clips, their encoder from a trained PF (--init) or random; checkpoints every
// --checkpoint-every iterations and --resume.
//
//   erd video-train --task pf --iterations 6000 --out runs/pf
//   erd video-train --task label --init models/pf.safetensors --clips 4 --out runs/label
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"
#include "erd/video/render_options.h"

namespace erd::cli {

struct VideoTrainFlags {
  DataFlags data;
  std::string task = "pf";
  std::string actions = "all";
  std::string out = "runs/pf";
  bool resume = false;
  long long iterations = 6000;
  long long batch = 16;
  double lr = 1e-3;
  std::string lr_drops = "4500:0.1";
  double jitter = 0.05;
  long long input = 128;
  unsigned long long seed = 1;
  long long checkpoint_every = 250;
  // The ERD tasks.
  std::string init = "models/pf.safetensors";
  long long clips = 4;
  long long clip_steps = 25;
  long long hidden = 256;
  long long decoder = 512;
  bool head = false;  // the PF's conv6 maps added to the decoder's (ours)
  long long test_clips = 8;
  long long validate_every = 100;
  long long pool = 0;  // the small-data run: training clips cut from this many fixed videos
  long long pool_frames = 50;
  video::RenderOptions render;  // the same flags as erd video-render
};

CLI::App* add_video_train(CLI::App& app, VideoTrainFlags& flags);
int run_video_train(const VideoTrainFlags& flags, bool quiet);

}  // namespace erd::cli
