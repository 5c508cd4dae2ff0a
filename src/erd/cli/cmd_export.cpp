#include "erd/cli/cmd_export.h"

#include <filesystem>
#include <iostream>
#include <optional>

#include "erd/cli/comma_list.h"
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

namespace {

// Several MLP files -> one ensemble file. The members must share the configuration and the
// statistics (the same data set); the provenance lists each file and its own, and keeps their
// training actions when they agree, so erd eval still notes unseen actions. An ensemble file
// among them gives all its members in its order (an ensemble grows without the members'
// checkpoints: an F16 member read back and written as F16 again keeps its bits).
Index export_mlp_ensemble(const std::vector<std::string>& files, const std::string& out,
                          bool half) {
  std::vector<train::MlpFile> loaded;
  std::vector<const models::MotionMlp*> members;
  io::JsonValue::Array sources;
  std::optional<std::string> actions;
  bool same_actions = true;
  for (const std::string& file : files) {
    ERD_CHECK(train::is_mlp_file(file), ErrorKind::kInvalidArgument, "export: ", file,
              " is not an MLP model file; only MLP files make an ensemble");
    loaded.push_back(train::load_mlp(file));
    const train::MlpFile& m = loaded.back();
    const data::NormStats& first = loaded.front().norm;
    ERD_CHECK(m.norm.mean == first.mean && m.norm.std == first.std && m.norm.used == first.used,
              ErrorKind::kInvalidArgument, "export: ", file,
              " was trained with other normalisation statistics than ", files.front(),
              " (another data set); an ensemble's members must share them");
    for (const models::MotionMlp* member : m.members()) members.push_back(member);
    io::JsonValue provenance;
    std::optional<std::string> member_actions;
    if (!m.provenance.empty()) {
      provenance = io::parse_json(m.provenance, file + " (erd.provenance)");
      if (const io::JsonValue* a = provenance.find("actions"); a != nullptr && a->is_string())
        member_actions = a->as_string();
    }
    if (&m == &loaded.front()) actions = member_actions;
    same_actions = same_actions && member_actions == actions;
    sources.push_back(io::JsonValue::object(
        {{"file", io::JsonValue::string(file)}, {"provenance", std::move(provenance)}}));
  }
  io::JsonValue::Object fields;
  if (same_actions && actions) fields.emplace_back("actions", io::JsonValue::string(*actions));
  fields.emplace_back("ensemble_of", io::JsonValue::array(std::move(sources)));
  train::save_mlp_ensemble(out, members, loaded.front().norm,
                           io::to_json(io::JsonValue::object(std::move(fields))), half);
  return static_cast<Index>(members.size()) * members.front()->params().size();
}

}  // namespace

CLI::App* add_export(CLI::App& app, ExportFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a model file from a checkpoint (no training state; --half for F16)");
  auto* model = cmd->add_option(
      "--model", f.model,
      "Checkpoint or model file (.safetensors) to export; several MLP files, comma-separated, "
      "make one ensemble file (their predictions averaged pass by pass; an ensemble file among "
      "them gives all its members)");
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
  if (f.model.find(',') != std::string::npos) {
    parameters = export_mlp_ensemble(split_commas(f.model), f.out, f.half);
  } else if (train::is_pose_model_file(f.model)) {
    const train::PoseFile m = train::load_pose_model(f.model);
    train::save_pose_model(f.out, *m.model, {nullptr, m.provenance, f.half});
    parameters = m.model->params().size();
  } else if (train::is_video_erd_file(f.model)) {
    const train::VideoErdFile m = train::load_video_erd(f.model);
    train::save_video_erd(f.out, *m.model, {nullptr, m.ahead, m.provenance, f.half});
    parameters = m.model->params().size();
  } else if (train::is_mlp_file(f.model)) {
    const train::MlpFile m = train::load_mlp(f.model);
    ERD_CHECK(m.models.size() == 1, ErrorKind::kInvalidArgument, f.model,
              " is an ensemble file already; export its members' files together instead");
    train::save_mlp(f.out, m.model(), m.norm, {nullptr, m.provenance, f.half});
    parameters = m.model().params().size();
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
