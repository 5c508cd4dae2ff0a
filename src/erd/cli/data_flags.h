// File: cli/data_flags.h
//
// Flags every data-reading subcommand shares (--data), and the provenance lines that start
// every results file: command line, commit, threads, build type, data directory.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace erd::cli {

struct DataFlags {
  std::optional<std::string> data;
};
void add_data_flags(CLI::App& app, DataFlags& flags);

// The flags of how a scoring command (erd eval, erd score) writes its report: --format,
// --decimals, --out, --results, --name.
void add_report_output_flags(CLI::App& cmd, std::string& format, int& decimals,
                             std::optional<std::string>& out, std::optional<std::string>& results,
                             std::string& name);

// Set by main before dispatch.
void set_command_line(int argc, char** argv);
std::vector<std::string> provenance(const std::string& data_dir);

}  // namespace erd::cli
