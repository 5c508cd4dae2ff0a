// File: cli/cmd_score.h
//
// `erd score`: another program's predictions for the test windows of `erd windows` (an
// .npz, eval/recorded_predictions.h has the layout) scored by erd eval's own code: the same
// windows, metrics and report (md, csv or json), with the published rows of the protocol.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"

namespace erd::cli {

struct ScoreFlags {
  DataFlags data;
  std::string predictions;
  std::string protocol = "srnn8";
  int stride = 10;
  std::string actions = "all";
  std::string metric = "euler";
  std::string horizons = "80,160,320,400,560,1000";
  std::string format = "md";
  int decimals = 2;
  std::string compare;
  std::optional<std::string> label;  // default: the predictions file's stem
  std::vector<std::string> notes;
  std::optional<std::string> out;
  std::optional<std::string> results;
  std::string name = "score";
};

CLI::App* add_score(CLI::App& app, ScoreFlags& flags);
int run_score(const ScoreFlags& flags, bool quiet);

}  // namespace erd::cli
