// File: cli/cmd_video_eval.h
//
// `erd video-eval`: the labelling curves of the video tasks (ERD paper Figure 4; docs/spec/video.md
// 1.5, 6) on subject 5's rendered crops: PCK of a trained per-frame detector (PF) against the
// radius normalised by the left-hip to right-shoulder distance, beside the Oracle (the true cell's
// centre, the bound the 12 x 12 grid sets), for all joints and per joint group; Markdown with PCK
// at 0.1, 0.2 and 0.3, and the whole curves as CSV.
//
//   erd video-eval --model runs/pf/checkpoint.safetensors --results results --name video
//
// --task forecast scores the joints 400 ms (10 frames at 25 fps) after each frame, on the grid
// of the box at the frame seen (docs/spec/video.md 4.4): NM (the PF's detection copied ahead), OF
// (the optical flow at the detection extrapolated, baselines/optical_flow.h), and two bounds from
// the exact motion, NM-exact (the true joints at t) and CV-exact (constant velocity from the true
// joints at t - 1 and t).
//
// --erd adds video ERDs (labellers or forecasters; several, comma-separated, named by
// --erd-names), each run causally over each clip from its first frame, and in labelling the
// left/right confusions of PF, VITERBI and each ERD (Figure 5; --confusions draws frames where
// the first ERD fixes them).
//
// The scored frames are clips of --clip consecutive 25 fps frames, one every --clip-every
// frames of each sequence and camera; VITERBI smooths the PF's maps over each clip.
//
// The methods run in train/video_eval.h and are scored and reported in eval/video_eval.h;
// this command joins the two and writes the files.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"
#include "erd/video/render_options.h"

namespace erd::cli {

struct VideoEvalFlags {
  DataFlags data;
  std::string task = "label";  // label: frame t; forecast: frame t + 10 (400 ms)
  std::string model;           // a pose-cnn file (PF, VITERBI, NM)
  std::string erd;             // video-erd files, comma-separated
  std::string erd_names;       // their method names, comma-separated
  std::string confusions;      // a PNG of Figure 5's examples
  std::string forecasts;       // a PNG of Figure 8's examples (--task forecast)
  std::string actions = "all";
  int subject = 5;             // 5 reports; a training subject tunes --viterbi-lambda
  long long clip = 50;         // consecutive 25 fps frames scored together (VITERBI's horizon)
  long long clip_every = 500;  // 25 fps frames between clip starts
  double viterbi_lambda = 0.5;
  unsigned long long seed = 1;
  long long batch = 32;
  std::optional<std::string> results;
  std::string name = "video";
  video::RenderOptions render;  // the same flags as erd video-render
};

CLI::App* add_video_eval(CLI::App& app, VideoEvalFlags& flags);
int run_video_eval(const VideoEvalFlags& flags, bool quiet);

}  // namespace erd::cli
