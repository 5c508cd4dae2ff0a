// File: cli/cmd_render.h
//
// `erd render`: a filmstrip PNG (or GIF / MP4 playing the tiles) of skeleton motion, one row
// per motion, tiles every --every frames, the body standing on a checkered floor. The camera:
// `treadmill` (root-relative poses, the body in place: the default), `fixed` (the integrated
// root trajectory, one camera for the row, the body moves through it) or `follow` (the same
// trajectory, the camera recentred on every tile, the floor moving under the body). With
// --model it draws the Figure 2 analogue for a test window: the ground truth and each model's
// continuation, the observed prefix in green, the future in blue (the body's left) and red
// (its right); --overlay draws the ground truth in grey inside every model's tiles.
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
  std::string camera = "treadmill";
  bool overlay = false;
  std::string out;
};

CLI::App* add_render(CLI::App& app, RenderFlags& flags);
int run_render(const RenderFlags& flags, bool quiet);

}  // namespace erd::cli
