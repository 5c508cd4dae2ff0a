// File: cli/cmd_video_train.h
//
// `erd video-train`: trains the per-frame detector (PF, the two-scale CNN of models/pose_cnn.h)
// on person crops rendered on the fly from the training subjects' mocap (train/video_data.h),
// and the video ERD labeller and forecaster (models/video_erd.h, train/video_erd_training.h)
// on clips, their encoder from a trained PF (--init) or random, a forecaster also from a
// trained labeller; checkpoints every --checkpoint-every iterations and --resume. With
// --holdout-subject every task leaves a training subject out and keeps the parameters of its
// best held-out PCK@0.2 as best.safetensors (holdout.csv); the test subject's loss
// (--test-clips, test.csv) is reported only, and only when asked for.
// The loop is erd train's (train/run_loop.h), its validations and logs train/video_validation.h's;
// this command parses the flags, checks a resumed run against them (train/resume_check.h),
// and builds the model and the data.
//
//   erd video-train --task pf --iterations 6000 --holdout-subject 9 --out runs/pf
//   erd video-train --task label --init models/pf-v2.safetensors --clips 4 --out runs/label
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
  std::string init = "models/pf-v2.safetensors";
  bool init_given = false;  // --task pf fine-tunes a PF file only when --init names one
  long long clips = 4;
  long long clip_steps = 25;
  long long hidden = 256;
  long long decoder = 512;
  bool head = false;               // the PF's conv6 maps added to the decoder's (ours)
  long long test_clips = 0;        // the test subject's loss, reported only (0: off)
  long long validate_every = 250;  // = --checkpoint-every: validations fall on checkpoints
  long long pool = 0;  // the small-data run: training clips cut from this many fixed videos
  long long pool_frames = 50;
  long long freeze_encoder = 0;   // steps that train only the new layers
  double encoder_lr_scale = 1.0;  // the encoder's learning rate / the new layers'
  long long reduce = 0;           // a 1x1 conv of CONV5 to this many channels, unpooled (0: pooled)
  bool no_context = false;        // the LSTM state reset at every frame (the control)
  // Every task: model selection on a training subject left out of training (0: none).
  // --validate-on (docs/spec/validation.md): subject:S sets it, test the test clips, none
  // neither; without it, or --holdout-subject, subject 9.
  std::string validate_on;
  int holdout_subject = 0;
  long long holdout_clips = 8;
  video::RenderOptions render;  // the same flags as erd video-render
};

CLI::App* add_video_train(CLI::App& app, VideoTrainFlags& flags);
int run_video_train(const VideoTrainFlags& flags, bool quiet);

}  // namespace erd::cli
