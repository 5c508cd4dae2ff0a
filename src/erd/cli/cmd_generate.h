// File: cli/cmd_generate.h
//
// `erd generate`: long synthesis (default 10 s) from a prefix, written as exp-map text,
// with the two checks of eval/motion_stats.h printed: the mean joint speed over the last
// 2 s against the data's (a frozen model is near 0) and the distance to the nearest
// training pose (an exploding model drifts far away).
//
// With --report NAME, the long-synthesis report of eval/synthesis.h instead: each model of a
// comma-separated --model continues many prefixes (subject 5's 8 test windows of each action,
// or --prefixes subject:S, a held-out training subject's files, for model selection) and
// the results go to DIR/NAME.md (summary tables), NAME.csv (one row per continuation) and
// NAME.speed.csv (speed against time), each with a provenance header.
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
  double temperature = 1.0;
  double variance_temperature = -1.0;  // < 0: the same as temperature
  double feedback_noise = 0.0;         // ERD family: std of the noise on each frame fed back
  // --report
  std::string report;
  std::string results = "results";
  std::string actions = "walking,eating,smoking";
  std::string prefixes = "test";  // "test" or "subject:S"
  std::string starts = "100,350,600";
};

CLI::App* add_generate(CLI::App& app, GenerateFlags& flags);
int run_generate(const GenerateFlags& flags, bool quiet);

}  // namespace erd::cli
