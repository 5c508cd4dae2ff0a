#include "erd/cli/cmd_export.h"

#include <filesystem>
#include <iostream>

#include "erd/train/checkpoint.h"

namespace erd::cli {

CLI::App* add_export(CLI::App& app, ExportFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a model file from a checkpoint (no training state; --half for F16)");
  cmd->add_option("--model", f.model, "Checkpoint or model file (.safetensors)")->required();
  cmd->add_option("--out", f.out, "Model file to write")->required();
  cmd->add_flag("--half", f.half, "Store the parameters as F16");
  return cmd;
}

int run_export(const ExportFlags& f, bool quiet) {
  const train::LoadedModel m = train::load_model(f.model);
  train::save_model(f.out, *m.model, m.norm, {nullptr, m.provenance, f.half});
  if (!quiet) {
    std::cerr << "export: " << f.out << ", " << m.model->params().size() << " parameters as "
              << (f.half ? "F16" : "F32") << ", " << std::filesystem::file_size(f.out)
              << " bytes\n";
  }
  return 0;
}

}  // namespace erd::cli
