// File: cli/cmd_generate.h
//
// `erd generate`: long synthesis (default 10 s) from a prefix, written as exp-map text,
// with the two checks of eval/motion_stats.h printed: the mean joint speed over the last
// 2 s against the data's (a frozen model is near 0) and the distance to the nearest
// training pose (an exploding model drifts far away).
#pragma once

#include <CLI/CLI.hpp>

#include "erd/cli/prefix.h"

namespace erd::cli {

struct GenerateFlags {
  PrefixFlags prefix;
  std::string model;
  double seconds = 10.0;
  std::string out = "-";
  bool sample = false;
  unsigned long long seed = 1;
};

CLI::App* add_generate(CLI::App& app, GenerateFlags& flags);
int run_generate(const GenerateFlags& flags, bool quiet);

}  // namespace erd::cli
