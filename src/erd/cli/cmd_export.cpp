#include "erd/cli/cmd_export.h"

#include <filesystem>
#include <iostream>

#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/io/atomic_file.h"
#include "erd/io/bvh_h36m.h"
#include "erd/kinematics/skeleton.h"
#include "erd/train/checkpoint.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"
#include "erd/train/mlp_training.h"

namespace erd::cli {

CLI::App* add_export(CLI::App& app, ExportFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a model file from a checkpoint (no training state; --half for F16)");
  auto* model =
      cmd->add_option("--model", f.model, "Checkpoint or model file (.safetensors) to export");
  auto* motion =
      cmd->add_option("--motion", f.motion, "Exp-map text file (99 values a line) to write as BVH");
  model->excludes(motion);
  cmd->add_option("--out", f.out, "File to write (.safetensors for --model, .bvh for --motion)")
      ->required();
  cmd->add_flag("--half", f.half, "--model: store the parameters as F16");
  cmd->add_option("--fps", f.fps,
                  "--motion: frame rate of the file (the release: 50; erd predict writes 25)")
      ->capture_default_str();
  cmd->add_option("--scale", f.scale, "--motion: multiply lengths (0.001 for metres)")
      ->capture_default_str();
  cmd->add_option("--root-steps", f.root_steps,
                  "--motion: raw steps each root increment stands for (2 for 25 fps motion kept "
                  "from 50 fps data, e.g. erd predict's text output)")
      ->check(CLI::Range(0.001, 1000.0))
      ->capture_default_str();
  cmd->add_flag("--no-lift", f.no_lift,
                "--motion: keep the root height as integrated (no floor at y = 0)");
  return cmd;
}

int run_export(const ExportFlags& f, bool quiet) {
  ERD_CHECK(!f.model.empty() || !f.motion.empty(), ErrorKind::kInvalidArgument,
            "export: give --model or --motion");
  if (!f.motion.empty()) {
    const Frames frames = data::read_expmap_file(f.motion, kinematics::kH36mDims);
    const io::Bvh bvh = io::h36m_to_bvh(frames, {f.fps, !f.no_lift, f.scale, f.root_steps});
    io::write_file_atomic(f.out, io::format_bvh(bvh));
    if (!quiet)
      std::cerr << "export: " << f.out << ", " << bvh.frames << " frames at " << f.fps << " fps\n";
    return 0;
  }
  Index parameters = 0;
  if (train::is_pose_model_file(f.model)) {
    const train::PoseFile m = train::load_pose_model(f.model);
    train::save_pose_model(f.out, *m.model, {nullptr, m.provenance, f.half});
    parameters = m.model->params().size();
  } else if (train::is_video_erd_file(f.model)) {
    const train::VideoErdFile m = train::load_video_erd(f.model);
    train::save_video_erd(f.out, *m.model, {nullptr, m.ahead, m.provenance, f.half});
    parameters = m.model->params().size();
  } else if (train::is_mlp_file(f.model)) {
    const train::MlpFile m = train::load_mlp(f.model);
    train::save_mlp(f.out, *m.model, m.norm, {nullptr, m.provenance, f.half});
    parameters = m.model->params().size();
  } else {
    const train::LoadedModel m = train::load_model(f.model);
    train::save_model(f.out, *m.model, m.norm, {nullptr, m.provenance, f.half});
    parameters = m.model->params().size();
  }
  if (!quiet) {
    std::cerr << "export: " << f.out << ", " << parameters << " parameters as "
              << (f.half ? "F16" : "F32") << ", " << std::filesystem::file_size(f.out)
              << " bytes\n";
  }
  return 0;
}

}  // namespace erd::cli
