// File: cli/prefix.h
//
// Where `erd predict` and `erd generate` get the motion they continue: an exp-map text
// file (its last --observe frames after resampling to 25 fps), or one of the standard
// subject-5 test windows (--action, --window 0..7), which also gives the ground truth.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"
#include "erd/core/frames.h"
#include "erd/kinematics/skeleton.h"

namespace erd::cli {

struct PrefixFlags {
  DataFlags data;
  std::optional<std::string> input;
  double input_fps = 50.0;
  std::string action = "walking";
  int window = 0;
  long long observe = 50;
};
void add_prefix_flags(CLI::App& cmd, PrefixFlags& flags);

struct Prefix {
  Frames observed;              // [observe, D] at the model's rate (Human3.6M: 99 dims, 25 fps)
  std::optional<Frames> truth;  // what followed, for test windows
  std::string description;
  // A BVH input's skeleton: the prediction is written back as BVH of it.
  std::optional<kinematics::Skeleton> skeleton;
  double fps = 25.0;  // the rate of `observed`
};
// fps: the rate the model was trained at (model_fps); a BVH --input is resampled to it.
Prefix load_prefix(const PrefixFlags& flags, Index future_frames, double fps = 25.0);
// The frame rate of a model's training data: "fps" in its provenance (models trained on an
// erd dataset store record it), else 25 (Human3.6M).
double model_fps(const std::string& model);

}  // namespace erd::cli
