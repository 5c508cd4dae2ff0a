// File: cli/cmd_windows.h
//
// `erd windows`: the test windows of a protocol (action, window, sub-action, first observed
// and first predicted frame) as CSV or JSON, and with --prefixes their observed frames as an
// .npz (eval/recorded_predictions.h has the layout), so that another program predicts from
// exactly the frames erd eval gives its own models and erd score scores the result.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"

namespace erd::cli {

struct WindowsFlags {
  DataFlags data;
  std::string protocol = "srnn8";
  int stride = 10;
  int observe = 50;
  std::string actions = "all";
  std::string format = "csv";
  std::optional<std::string> out;
  std::optional<std::string> prefixes;
};

CLI::App* add_windows(CLI::App& app, WindowsFlags& flags);
int run_windows(const WindowsFlags& flags, bool quiet);

}  // namespace erd::cli
