// File: cli/cmd_render.h
//
// `erd render`: a filmstrip PNG of skeleton motion, one row per motion, tiles every
// --every frames (root-relative poses, the body facing the camera, standing on a checkered
// floor). With --model it draws the Figure 2 analogue for a test window: the ground truth
// and the model's continuation, the observed prefix in green, the future in blue (the
// body's left) and red (its right).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "erd/cli/prefix.h"

namespace erd::cli {

struct RenderFlags {
  PrefixFlags prefix;
  std::vector<std::string> motions;
  double fps = 50.0;
  std::string model;
  long long start = 0;
  long long every = 5;
  long long count = 12;
  long long size = 200;
  std::string out;
};

CLI::App* add_render(CLI::App& app, RenderFlags& flags);
int run_render(const RenderFlags& flags, bool quiet);

}  // namespace erd::cli
