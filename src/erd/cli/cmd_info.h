// File: cli/cmd_info.h
//
// `erd info`: what the data set holds (files and frames per subject), which files are
// missing, which actions can be tested, and the normalisation split of the training set.
// `erd info --model FILE`: what a model or checkpoint file is (kind, parameters, storage,
// whether it can be resumed, its configuration and how it was made).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"

namespace erd::cli {

struct InfoFlags {
  DataFlags data;
  std::optional<std::string> model;
};

CLI::App* add_info(CLI::App& app, InfoFlags& flags);
int run_info(const InfoFlags& flags, bool quiet);

}  // namespace erd::cli
