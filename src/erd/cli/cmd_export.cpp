#include "erd/cli/cmd_export.h"

#include <filesystem>
#include <iostream>
#include <optional>

#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/io/atomic_file.h"
#include "erd/io/bvh_h36m.h"
#include "erd/kinematics/skeleton.h"
#include "erd/train/checkpoint.h"
#include "erd/train/mlp_training.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"

namespace erd::cli {

namespace {

// The provenance of a file made from several: each file with its own provenance under `key`,
// and their training actions when they all agree, so erd eval still notes unseen actions.
std::string combined_provenance(const std::vector<std::string>& files,
                                const std::vector<std::string>& provenances, const char* key) {
  io::JsonValue::Array sources;
  std::optional<std::string> actions;
  bool same_actions = true;
  for (std::size_t i = 0; i < files.size(); ++i) {
    io::JsonValue provenance;
    std::optional<std::string> own;
    if (!provenances[i].empty()) {
      provenance = io::parse_json(provenances[i], files[i] + " (erd.provenance)");
      if (const io::JsonValue* a = provenance.find("actions"); a != nullptr && a->is_string())
        own = a->as_string();
    }
    if (i == 0) actions = own;
    same_actions = same_actions && own == actions;
    sources.push_back(io::JsonValue::object(
        {{"file", io::JsonValue::string(files[i])}, {"provenance", std::move(provenance)}}));
  }
  io::JsonValue::Object fields;
  if (same_actions && actions) fields.emplace_back("actions", io::JsonValue::string(*actions));
  fields.emplace_back(key, io::JsonValue::array(std::move(sources)));
  return io::to_json(io::JsonValue::object(std::move(fields)));
}

// Several MLP files -> one ensemble file. The members must share the configuration and the
// statistics (the same data set). An ensemble file among them gives all its members in its
// order (an ensemble grows without the members' checkpoints: an F16 member read back and
// written as F16 again keeps its bits).
Index export_mlp_ensemble(const std::vector<std::string>& files, const std::string& out,
                          io::DType dtype) {
  std::vector<train::MlpFile> loaded;
  std::vector<const models::MotionMlp*> members;
  std::vector<std::string> provenances;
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
    provenances.push_back(m.provenance);
  }
  train::save_mlp_ensemble(out, members, loaded.front().norm,
                           combined_provenance(files, provenances, "ensemble_of"), dtype);
  return static_cast<Index>(members.size()) * members.front()->params().size();
}

// Several ERD, ERD-GMM or LSTM-3LR files -> one of the same kind whose parameters are their
// mean (snapshots of one run's low-learning-rate phase averaged, as in stochastic weight
// averaging: one network, not an ensemble). The files must share the configuration and the
// statistics; the sum is kept in double so the order of the files does not matter beyond
// float rounding of the result.
Index export_average(const std::vector<std::string>& files, const std::string& out,
                     io::DType dtype) {
  ERD_CHECK(files.size() >= 2, ErrorKind::kInvalidArgument,
            "export --average: give two or more comma-separated --model files");
  std::optional<train::LoadedModel> first;
  std::vector<double> sum;
  std::vector<std::string> provenances;
  for (const std::string& file : files) {
    ERD_CHECK(!train::is_mlp_file(file), ErrorKind::kInvalidArgument, "export --average: ", file,
              " is an MLP file (MLP files make an ensemble, without --average)");
    train::LoadedModel m = train::load_model(file);
    provenances.push_back(m.provenance);
    if (!first) {
      sum.assign(m.model->params().params().begin(), m.model->params().params().end());
      first = std::move(m);
      continue;
    }
    ERD_CHECK(
        train::config_to_json(m.model->config()) == train::config_to_json(first->model->config()),
        ErrorKind::kInvalidArgument, "export --average: ", file, " has another configuration than ",
        files.front(), "; averaged files must share it");
    ERD_CHECK(m.norm.mean == first->norm.mean && m.norm.std == first->norm.std &&
                  m.norm.used == first->norm.used,
              ErrorKind::kInvalidArgument, "export --average: ", file,
              " was trained with other normalisation statistics than ", files.front(),
              " (another data set); averaged files must share them");
    const std::span<const float> p = m.model->params().params();
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += p[i];
  }
  const std::span<float> mean = first->model->params().params();
  for (std::size_t i = 0; i < sum.size(); ++i)
    mean[i] = static_cast<float>(sum[i] / static_cast<double>(files.size()));
  train::save_model(out, *first->model, first->norm,
                    {nullptr, combined_provenance(files, provenances, "average_of"), dtype});
  return first->model->params().size();
}

}  // namespace

CLI::App* add_export(CLI::App& app, ExportFlags& f) {
  CLI::App* cmd = app.add_subcommand("export",
                                     "Write a model file from a checkpoint (no training state; "
                                     "--dtype f16 or bf16 for half the size)");
  auto* model = cmd->add_option(
      "--model", f.model,
      "Checkpoint or model file (.safetensors) to export; several MLP files, comma-separated, "
      "make one ensemble file (their predictions averaged pass by pass; an ensemble file among "
      "them gives all its members); with --average, several ERD / LSTM-3LR files make one");
  auto* motion =
      cmd->add_option("--motion", f.motion, "Exp-map text file (99 values a line) to write as BVH");
  model->excludes(motion);
  cmd->add_option("--out", f.out, "File to write (.safetensors for --model, .bvh for --motion)")
      ->required();
  auto* dtype = cmd->add_option("--dtype", f.dtype,
                                "--model: store the parameters as f32, f16 (shipped models) or "
                                "bf16 (what --precision bf16 computes with)")
                    ->check(CLI::IsMember({"f32", "f16", "bf16"}))
                    ->capture_default_str();
  cmd->add_flag("--half", f.half, "--model: the same as --dtype f16")->excludes(dtype);
  cmd->add_flag("--average", f.average,
                "--model: average the parameters of the comma-separated ERD-family files (e.g. "
                "snapshots of erd train --keep-every) into one network");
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
  const io::DType dtype = f.half || f.dtype == "f16" ? io::DType::kF16
                          : f.dtype == "bf16"        ? io::DType::kBF16
                                                     : io::DType::kF32;
  Index parameters = 0;
  ERD_CHECK(!f.average || f.model.find(',') != std::string::npos, ErrorKind::kInvalidArgument,
            "export --average: give two or more comma-separated --model files");
  if (f.average) {
    parameters = export_average(split_commas(f.model), f.out, dtype);
  } else if (f.model.find(',') != std::string::npos) {
    parameters = export_mlp_ensemble(split_commas(f.model), f.out, dtype);
  } else if (train::is_pose_model_file(f.model)) {
    const train::PoseFile m = train::load_pose_model(f.model);
    train::save_pose_model(f.out, *m.model, {nullptr, m.provenance, dtype});
    parameters = m.model->params().size();
  } else if (train::is_video_erd_file(f.model)) {
    const train::VideoErdFile m = train::load_video_erd(f.model);
    train::save_video_erd(f.out, *m.model, {nullptr, m.ahead, m.provenance, dtype});
    parameters = m.model->params().size();
  } else if (train::is_mlp_file(f.model)) {
    const train::MlpFile m = train::load_mlp(f.model);
    ERD_CHECK(m.models.size() == 1, ErrorKind::kInvalidArgument, f.model,
              " is an ensemble file already; export its members' files together instead");
    train::save_mlp(f.out, m.model(), m.norm, {nullptr, m.provenance, dtype});
    parameters = m.model().params().size();
  } else {
    const train::LoadedModel m = train::load_model(f.model);
    train::save_model(f.out, *m.model, m.norm, {nullptr, m.provenance, dtype});
    parameters = m.model->params().size();
  }
  if (!quiet) {
    std::cerr << "export: " << f.out << ", " << parameters << " parameters as "
              << io::dtype_name(dtype) << ", " << std::filesystem::file_size(f.out) << " bytes\n";
  }
  return 0;
}

}  // namespace erd::cli
