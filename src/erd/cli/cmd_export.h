// File: cli/cmd_export.h
//
// `erd export`: turns a training checkpoint into a model file to ship or share: the
// parameters (optionally as F16, half the size), the normalisation statistics and the
// configuration, without the optimiser buffers and training state.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace erd::cli {

struct ExportFlags {
  std::string model;
  std::string out;
  bool half = false;
};

CLI::App* add_export(CLI::App& app, ExportFlags& flags);
int run_export(const ExportFlags& flags, bool quiet);

}  // namespace erd::cli
