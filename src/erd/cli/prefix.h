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
  Frames observed;              // [observe, 99] at 25 fps
  std::optional<Frames> truth;  // what followed, for test windows
  std::string description;
};
Prefix load_prefix(const PrefixFlags& flags, Index future_frames);

}  // namespace erd::cli
