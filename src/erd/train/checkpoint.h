// File: train/checkpoint.h
//
// The ERD's and LSTM-3LR's model files and training checkpoints, in the frame every erd model
// file shares (train/model_file.h, docs/spec/formats.md 1.5): the parameters under their
// PyTorch state_dict names (an LSTM layer's single bias is written as bias_ih_l<k> with a zero
// bias_hh_l<k>, and the two are summed on reading), the normalisation statistics, and the
// model configuration as JSON in the metadata. A training checkpoint adds the optimiser
// buffers and the trainer state, so `erd train --resume` continues exactly. Written atomically.
//
//   save_model("models/erd.safetensors", model, stats, {});
//   LoadedModel m = load_model("models/erd.safetensors");
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "erd/data/normalization.h"
#include "erd/io/safetensors.h"
#include "erd/models/erd.h"
#include "erd/nn/optim.h"
#include "erd/train/model_file.h"
#include "erd/train/trainer.h"

namespace erd::train {

struct CheckpointExtras {
  const Trainer* trainer = nullptr;   // training state and optimiser buffers, if any
  std::string provenance;             // JSON text (command, commit, seed, ...), optional
  io::DType dtype = io::DType::kF32;  // of the parameters (F16/BF16 for shipped models;
                                      // statistics stay F64)
};

void save_model(const std::filesystem::path& path, const models::ErdModel& model,
                const data::NormStats& norm, const CheckpointExtras& extras);

struct LoadedModel {
  std::unique_ptr<models::ErdModel> model;
  data::NormStats norm;
  std::optional<TrainConfig> train_config;
  std::optional<TrainState> train_state;
  nn::SgdMomentum sgd;  // restored buffers (empty when the file has none)
  nn::Adam adam;
  std::string provenance;
};

LoadedModel load_model(const std::filesystem::path& path);
// The same from a file already parsed (the fuzzer, tools); `source` names it in errors.
LoadedModel load_model(const io::Safetensors& st, const std::string& source);

// The JSON forms kept in the metadata (also used for the models/ sidecars).
std::string config_to_json(const models::ErdConfig& config);
models::ErdConfig config_from_json(const std::string& json, const std::string& source);
std::string train_config_to_json(const TrainConfig& config);
TrainConfig train_config_from_json(const std::string& json, const std::string& source);

}  // namespace erd::train
