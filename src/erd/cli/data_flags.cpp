#include "erd/cli/data_flags.h"

#include "erd/core/parallel.h"

#include "erd_git_commit.h"  // generated at every build: ERD_GIT_COMMIT (cmake/git_commit.cmake)

#ifndef ERD_BUILD_TYPE
#define ERD_BUILD_TYPE "unknown"
#endif

namespace erd::cli {
namespace {
std::string g_command_line;
}

void add_data_flags(CLI::App& app, DataFlags& flags) {
  app.add_option("--data", flags.data,
                 "Human3.6M exp-map folder (S1 ... S11); default: $ERD_DATA, else "
                 "../shared/data/h3.6m/dataset");
}

void add_report_output_flags(CLI::App& cmd, std::string& format, int& decimals,
                             std::optional<std::string>& out, std::optional<std::string>& results,
                             std::string& name) {
  cmd.add_option("--format", format, "Output on stdout: md, csv or json")
      ->check(CLI::IsMember({"md", "csv", "json"}))
      ->capture_default_str();
  cmd.add_option("--decimals", decimals, "Decimals in the Markdown table")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  cmd.add_option("--out", out, "Also write the output (with a provenance header) to this file");
  cmd.add_option("--results", results, "Write NAME.md, NAME.csv and NAME.json into this folder");
  cmd.add_option("--name", name, "File stem for --results")->capture_default_str();
}

void set_command_line(int argc, char** argv) {
  g_command_line = "erd";
  for (int i = 1; i < argc; ++i) g_command_line += std::string(" ") + argv[i];
}

std::vector<std::string> provenance(const std::string& data_dir) {
  return {"command: " + g_command_line, std::string("commit: ") + ERD_GIT_COMMIT,
          "threads: " + std::to_string(core::threads()), std::string("build: ") + ERD_BUILD_TYPE,
          "data: " + data_dir};
}

}  // namespace erd::cli
