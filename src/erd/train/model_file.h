// File: train/model_file.h
//
// The frame every erd model file shares, in safetensors (docs/spec/formats.md 1.5), and the
// pieces its writers and readers have in common: the metadata keys (erd.model, erd.config,
// erd.train_state), the normalisation statistics, the parameter tensors, the Adam state and
// the members of every network trainer's erd.train_config. The ERD's own file is
// train/checkpoint.h; the CRBM's, GPDM's, MLP's and video networks' are beside their trainers.
//
//   io::Safetensors st = model_file("mlp", config_json);
//   add_param_tensors(st, model.params(), io::DType::kF32);
//   add_norm_tensors(st, norm);
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "erd/core/types.h"
#include "erd/data/normalization.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/nn/optim.h"
#include "erd/nn/param_store.h"

namespace erd::train {

// The frame every erd model file shares (docs/spec/formats.md 1.5): the safetensors "format" tag,
// erd's file-format version, erd.model (what the file holds: "erd", "crbm", "pose-cnn", ...) and
// erd.config (its configuration as JSON); each model's writer adds the rest.
io::Safetensors model_file(std::string_view model, std::string config_json);
// The erd.config of a file that must hold `model`: kParse naming `what` ("a CRBM model") when
// erd.model says otherwise, and when erd.config is missing.
std::string model_config(const io::Safetensors& st, std::string_view model, std::string_view what,
                         const std::string& source);
// Whether the file at `path` says it holds `model` (reads and checks the whole file).
bool is_model_file(const std::filesystem::path& path, std::string_view model);

// The normalisation statistics every model file carries (norm.mean, norm.std,
// norm.dims_to_use; docs/spec/formats.md 1.5), shared by the network, CRBM and GPDM files. Reading
// checks that every used dim lies inside the frame and derives the ignored dims.
void add_norm_tensors(io::Safetensors& st, const data::NormStats& norm);
data::NormStats read_norm_tensors(const io::Safetensors& st, const std::string& source);

// The parameters of every network file: one tensor per ParamStore entry under its name, as
// `dtype`: F32 (checkpoints), F16 or BF16 (shipped models, `erd export --dtype`; any other is
// kInvalidArgument); reading checks each shape against the configuration and widens F16 and
// BF16 exactly. stored_float_values counts the F32/F16/BF16 values a file holds, the bound a
// configuration read from the same file may not exceed (checked before the model allocates).
// `prefix` goes before every name (an ensemble's "member0.", ...).
void add_param_tensors(io::Safetensors& st, const nn::ParamStore& ps, io::DType dtype,
                       std::string_view prefix = "");
// One such parameter tensor (also for values that are not in a ParamStore).
io::Tensor param_tensor(std::string name, std::vector<std::int64_t> shape,
                        std::span<const float> values, io::DType dtype);
void read_param_tensors(const io::Safetensors& st, nn::ParamStore& ps, const std::string& source,
                        std::string_view prefix = "");
Index stored_float_values(const io::Safetensors& st);

// Pieces every trainer's file shares: the Adam buffers as F32 tensors optim.adam_m and
// optim.adam_v (left out when empty; read back only when present, kShape unless each holds
// `size` values).
void add_adam_tensors(io::Safetensors& st, const nn::Adam& adam);
void read_adam_tensors(const io::Safetensors& st, nn::Adam& adam, Index size,
                       const std::string& source);
// A training checkpoint's erd.train_state, which a file with erd.train_config must have (kParse
// otherwise), parsed as "<source> erd.train_state" with its layout checked against `params`
// (check_param_layout).
io::JsonValue read_train_state(const io::Safetensors& st, const nn::ParamStore& params,
                               const std::string& source);
// The state of an Adam trainer that counts iterations (the MLP, the video networks):
// erd.train_state {"iteration", "adam_t", "param_layout"} and the Adam buffers; reading needs
// erd.train_state and checks the layout (check_param_layout).
void add_adam_train_state(io::Safetensors& st, long long iteration, const nn::Adam& adam,
                          const nn::ParamStore& params);
long long read_adam_train_state(const io::Safetensors& st, nn::Adam& adam,
                                const nn::ParamStore& params, const std::string& source);
// A checkpoint's optimiser buffers are flat, in the order of its parameters when it was saved
// (erd.train_state's "param_layout", nn::ParamStore::layout). One of another order would
// resume with every moment on the wrong parameter, silently: kInvalidArgument naming both
// layouts. Files saved before the layout was recorded have none and are not checked.
void check_param_layout(const io::JsonReader& train_state, const nn::ParamStore& params,
                        const std::string& source);
// A step schedule's drops as JSON [[iteration, factor], ...], and such [iteration, value]
// pairs read back (elements past the second of a pair are ignored, as they always were).
io::JsonValue schedule_drops_json(const nn::StepSchedule& schedule);
std::vector<std::pair<long long, double>> iteration_pairs_from(const io::JsonReader& pairs);
// What every network trainer's erd.train_config holds, read into any configuration with
// these members: "batch", "iterations", the step schedule ("lr" and its drops, "lr_drops")
// and "seed", which must be present, though a value that is not an unsigned integer reads as
// seed 1 (as it always has).
nn::StepSchedule schedule_from(const io::JsonReader& train_config);
std::uint64_t seed_from(const io::JsonReader& train_config);
template <typename Config>
void read_run_members(const io::JsonReader& train_config, Config& config) {
  config.batch = train_config.index("batch");
  config.iterations = train_config.index("iterations");
  config.lr = schedule_from(train_config);
  config.seed = seed_from(train_config);
}
// The writers' side of read_run_members: those members, for a trainer's erd.train_config to
// add its own to.
template <typename Config>
io::JsonValue::Object run_members_json(const Config& config) {
  using io::JsonValue;
  return {{"batch", JsonValue::integer(config.batch)},
          {"iterations", JsonValue::integer(config.iterations)},
          {"lr", JsonValue::number(config.lr.base)},
          {"lr_drops", schedule_drops_json(config.lr)},
          {"seed", JsonValue::integer(static_cast<std::int64_t>(config.seed))}};
}

// What the files of the Adam trainers (the MLP, the PF, the video ERD) hold beyond their
// model: a checkpoint (`trainer` given) adds the trainer's erd.train_config, as
// `train_config_json(trainer->config())` writes it, and its state (add_adam_train_state).
template <typename Trainer, typename ConfigJson>
void add_adam_checkpoint(io::Safetensors& st, const Trainer* trainer, const nn::ParamStore& params,
                         const ConfigJson& train_config_json) {
  if (trainer == nullptr) return;
  st.metadata.emplace_back("erd.train_config", train_config_json(trainer->config()));
  add_adam_train_state(st, trainer->iteration(), trainer->adam(), params);
}
// The readers' side, into a file struct with the members provenance, train_config (an
// optional), iteration and adam: erd.provenance ("" when absent) and, where the file has
// erd.train_config, the configuration (`read_config(json, what)`) and the trainer's state.
template <typename File, typename ReadConfig>
void read_adam_checkpoint(const io::Safetensors& st, const nn::ParamStore& params,
                          const std::string& source, const ReadConfig& read_config, File& file) {
  file.provenance = st.meta("erd.provenance").value_or("");
  if (const auto tc = st.meta("erd.train_config")) {
    file.train_config = read_config(*tc, source + " erd.train_config");
    file.iteration = read_adam_train_state(st, file.adam, params, source);
  }
}

}  // namespace erd::train
