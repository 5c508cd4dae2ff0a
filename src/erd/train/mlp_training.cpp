#include "erd/train/mlp_training.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/kinematics/positions.h"
#include "erd/train/data_parallel.h"
#include "erd/train/model_file.h"

namespace erd::train {
namespace {

using io::JsonValue;

std::string model_config_json(const models::MotionMlpConfig& c) {
  JsonValue::Object members({
      {"dims", JsonValue::integer(c.dims)},
      {"observed", JsonValue::integer(c.observed)},
      {"predicted", JsonValue::integer(c.predicted)},
      {"blocks", JsonValue::integer(c.blocks)},
      {"dct", JsonValue::boolean(c.dct)},
      {"layer_norm", JsonValue::boolean(c.layer_norm)},
      {"residual_output", JsonValue::boolean(c.residual_output)},
      {"velocity_weight", JsonValue::number(c.velocity_weight)},
  });
  // Exp-map files (all those from before the option) carry no "space".
  if (c.space == models::MlpSpace::kPositions)
    members.emplace_back("space", JsonValue::string("positions"));
  return io::to_json(JsonValue::object(std::move(members)));
}

models::MotionMlpConfig model_config_from(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  models::MotionMlpConfig c;
  c.dims = r.index("dims");
  c.observed = r.index("observed");
  c.predicted = r.index("predicted");
  c.blocks = r.index("blocks");
  c.dct = r.boolean("dct");
  c.layer_norm = r.boolean("layer_norm");
  c.residual_output = r.boolean("residual_output");
  c.velocity_weight = r.number("velocity_weight");
  // Exp-map files (all those from before the option) carry no "space".
  const std::string space = r.string_or("space", "expmap");
  ERD_CHECK(space == "positions" || space == "expmap", ErrorKind::kParse, source, ": space \"",
            space, "\", expected \"expmap\" or \"positions\"");
  if (space == "positions") c.space = models::MlpSpace::kPositions;
  ERD_CHECK(c.space != models::MlpSpace::kPositions ||
                c.dims == 3 * static_cast<Index>(kinematics::kPredictedJoints.size()),
            ErrorKind::kParse, source, ": a position model of ", c.dims, " values, expected ",
            3 * kinematics::kPredictedJoints.size(), " (the 22 predicted joints)");
  return c;
}

std::string train_config_json(const MlpTrainConfig& t) {
  JsonValue::Object members = run_members_json(t);
  members.insert(members.end(), {{"weight_decay", JsonValue::number(t.weight_decay)},
                                 {"reverse", JsonValue::boolean(t.reverse)},
                                 {"rollout", JsonValue::integer(t.rollout)}});
  if (!t.init.empty()) members.emplace_back("init", JsonValue::string(t.init));
  return io::to_json(JsonValue::object(std::move(members)));
}

MlpTrainConfig train_config_from(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  MlpTrainConfig t;
  read_run_members(r, t);
  t.weight_decay = r.number("weight_decay");
  t.reverse = r.boolean("reverse");
  // Checkpoints written before the rollout option trained one pass per window.
  t.rollout = r.index_or("rollout", t.rollout);
  ERD_CHECK(t.rollout >= 1, ErrorKind::kParse, source, ": rollout is ", t.rollout,
            ", expected >= 1");
  t.init = r.string_or("init", t.init);
  return t;
}

// The metadata every MLP file carries, single model or ensemble: the model kind and
// configuration, what the values are, and where the file came from.
io::Safetensors mlp_file_frame(const std::string& config_json, const std::string& provenance) {
  io::Safetensors st = model_file("mlp", config_json);
  st.metadata.emplace_back(
      "erd.representation",
      R"({"fps":25,"units":"radians","values":"raw exp map of norm.dims_to_use"})");
  if (!provenance.empty()) st.metadata.emplace_back("erd.provenance", provenance);
  return st;
}

}  // namespace

MlpTrainer::MlpTrainer(models::MotionMlp& model, std::shared_ptr<const data::Streams> streams,
                       MlpTrainConfig config)
    : model_(model), streams_(std::move(streams)), config_(std::move(config)) {
  const auto& c = model_.config();
  ERD_CHECK(config_.rollout >= 1, ErrorKind::kInvalidArgument, "mlp training: rollout ",
            config_.rollout, ", expected >= 1");
  const Index span = mlp_window_frames(c, config_);
  ERD_CHECK(config_.batch >= 1, ErrorKind::kInvalidArgument, "mlp training: batch ", config_.batch);
  ERD_CHECK(streams_->dims() == c.dims, ErrorKind::kShape, "mlp training: streams have ",
            streams_->dims(), " dims, the model ", c.dims);
  for (Index s = 0; s < streams_->count(); ++s) {
    for (Index a = 0; a + span <= streams_->frames(s); ++a) windows_.emplace_back(s, a);
  }
  ERD_CHECK(!windows_.empty(), ErrorKind::kInvalidArgument,
            "mlp training: no stream is long enough for one window of ", span, " frames");
  seq_.assign(static_cast<std::size_t>(span * config_.batch * c.dims), 0.0f);
  y_.assign(static_cast<std::size_t>((span - c.observed) * config_.batch * c.dims), 0.0f);
}

Index mlp_window_frames(const models::MotionMlpConfig& model, const MlpTrainConfig& train) {
  return model.observed + train.rollout * model.predicted;
}

void MlpTrainer::restore(long long iteration, nn::Adam adam) {
  iteration_ = iteration;
  adam_ = std::move(adam);
}

MlpStepReport MlpTrainer::step() {
  const auto& c = model_.config();
  const Index B = config_.batch, D = c.dims, T = c.observed, P = c.predicted;
  const Index span = mlp_window_frames(c, config_);
  // Every rank draws the whole batch from the same stream and keeps its share of it
  // (train/data_parallel.h), laid out [T, share, D].
  const Shard shard = shard_of(B);
  Rng rng = Rng(config_.seed, static_cast<std::uint64_t>(iteration_) + 1).split("mlp-batch");
  for (Index b = 0; b < B; ++b) {
    const auto [s, a] = windows_[rng.below(windows_.size())];
    const bool reverse = config_.reverse && rng.uniform() < 0.5;
    if (b < shard.begin || b >= shard.begin + shard.count) continue;
    const Index col = b - shard.begin;
    rows_.resize(static_cast<std::size_t>(span * D));
    streams_->read(s, a, span, rows_.data());
    for (Index k = 0; k < span; ++k) {
      const Index frame = reverse ? span - 1 - k : k;
      float* dst = k < T ? seq_.data() + (k * shard.count + col) * D
                         : y_.data() + ((k - T) * shard.count + col) * D;
      std::copy_n(rows_.data() + frame * D, D, dst);
    }
  }
  model_.params().zero_grads();
  double local_loss = 0.0;
  if (shard.count > 0) {
    const Index frame = shard.count * D;  // values per time step
    for (Index pass = 0; pass < config_.rollout; ++pass) {
      const float* pred = model_.forward(seq_.data() + pass * P * frame, shard.count);
      local_loss += model_.loss(y_.data() + pass * P * frame);
      model_.backward();
      if (pass + 1 < config_.rollout)
        std::copy_n(pred, P * frame, seq_.data() + (T + pass * P) * frame);
    }
    if (config_.rollout > 1) {
      const double inv = 1.0 / static_cast<double>(config_.rollout);
      local_loss *= inv;
      for (float& g : model_.params().grads()) g *= static_cast<float>(inv);
    }
  }
  const double loss = reduce_step(model_.params().grads(), local_loss, shard.count, B);
  ERD_CHECK(std::isfinite(loss), ErrorKind::kNumeric, "mlp training: the loss is ", loss,
            " at iteration ", iteration_ + 1);
  auto grads = model_.params().grads();
  const double norm = nn::global_norm(grads);
  if (config_.weight_decay > 0.0) {
    const auto params = model_.params().params();
    const auto wd = static_cast<float>(config_.weight_decay);
    for (std::size_t i = 0; i < grads.size(); ++i) grads[i] += wd * params[i];
  }
  const double lr = config_.lr.at(iteration_);
  adam_.step(model_.params().params(), grads, lr);
  ++iteration_;
  return {iteration_, loss, norm, lr};
}

std::vector<Index> mlp_dims(const data::NormStats& norm) {
  std::vector<Index> out;
  for (Index d : norm.used) {
    if (d >= 6) out.push_back(d);
  }
  return out;
}

data::NormStats mlp_norm_stats(const data::NormStats& norm) {
  data::NormStats out = norm;
  out.used = mlp_dims(norm);
  out.ignored.clear();
  for (Index d = 0; d < static_cast<Index>(out.mean.size()); ++d) {
    if (std::find(out.used.begin(), out.used.end(), d) == out.used.end()) out.ignored.push_back(d);
  }
  return out;
}

Frames select_dims(const Frames& frames, const std::vector<Index>& dims) {
  Frames out(frames.rows(), static_cast<Index>(dims.size()));
  for (Index t = 0; t < frames.rows(); ++t) {
    for (std::size_t k = 0; k < dims.size(); ++k)
      out(t, static_cast<Index>(k)) = frames(t, dims[k]);
  }
  return out;
}

Frames mlp_values(const models::MotionMlpConfig& config, const data::NormStats& norm,
                  const Frames& frames) {
  if (config.space == models::MlpSpace::kExpMap) return select_dims(frames, norm.used);
  Frames out = kinematics::select_joints(kinematics::root_relative_positions(frames),
                                         kinematics::kPredictedJoints);
  for (float& v : out.values()) v *= kMetresPerMm;
  return out;
}

Frames mlp_predict(models::MotionMlp& model, const data::NormStats& norm, const Frames& observed,
                   Index n_future) {
  models::MotionMlp* one = &model;
  return mlp_predict(std::span<models::MotionMlp* const>(&one, 1), norm, observed, n_future);
}

Frames mlp_predict(std::span<models::MotionMlp* const> members, const data::NormStats& norm,
                   const Frames& observed, Index n_future) {
  // select_dims reads the used dims without a bound: a narrower frame would be read past its end.
  ERD_CHECK(observed.cols() == static_cast<Index>(norm.mean.size()), ErrorKind::kShape,
            "mlp_predict: frames have ", observed.cols(), " dims, the statistics ",
            norm.mean.size());
  const models::MotionMlpConfig& config = members.front()->config();
  Frames future = models::generate_mean(members, mlp_values(config, norm, observed), n_future);
  if (config.space == models::MlpSpace::kPositions) {
    for (float& v : future.values()) v /= kMetresPerMm;
    return kinematics::complete_positions(future);
  }
  Frames out(n_future, static_cast<Index>(norm.mean.size()));
  for (Index t = 0; t < n_future; ++t) {
    for (Index d = 0; d < out.cols(); ++d) out(t, d) = static_cast<float>(norm.mean[d]);
    for (std::size_t k = 0; k < norm.used.size(); ++k)
      out(t, norm.used[k]) = future(t, static_cast<Index>(k));
  }
  return out;
}

void save_mlp(const std::filesystem::path& path, const models::MotionMlp& model,
              const data::NormStats& norm, const MlpFileExtras& extras) {
  io::Safetensors st = mlp_file_frame(model_config_json(model.config()), extras.provenance);
  add_param_tensors(st, model.params(), extras.dtype);
  add_norm_tensors(st, norm);
  add_adam_checkpoint(st, extras.trainer, model.params(), train_config_json);
  io::write_safetensors(path, st);
}

void save_mlp_ensemble(const std::filesystem::path& path,
                       std::span<const models::MotionMlp* const> members,
                       const data::NormStats& norm, const std::string& provenance,
                       io::DType dtype) {
  ERD_CHECK(members.size() >= 2 && members.size() <= kMaxEnsemble, ErrorKind::kInvalidArgument,
            "an MLP ensemble needs 2 to ", kMaxEnsemble, " models, got ", members.size());
  const std::string config_json = model_config_json(members.front()->config());
  for (std::size_t k = 1; k < members.size(); ++k) {
    ERD_CHECK(model_config_json(members[k]->config()) == config_json, ErrorKind::kInvalidArgument,
              "MLP ensemble: model ", k + 1, " has another configuration than model 1 (",
              model_config_json(members[k]->config()), " vs ", config_json, ")");
  }
  io::Safetensors st = mlp_file_frame(config_json, provenance);
  st.metadata.emplace_back("erd.ensemble", std::to_string(members.size()));
  for (std::size_t k = 0; k < members.size(); ++k)
    add_param_tensors(st, members[k]->params(), dtype, "member" + std::to_string(k) + ".");
  add_norm_tensors(st, norm);
  io::write_safetensors(path, st);
}

std::vector<models::MotionMlp*> MlpFile::members() const {
  std::vector<models::MotionMlp*> out;
  for (const auto& m : models) out.push_back(m.get());
  return out;
}

bool is_mlp_file(const std::filesystem::path& path) { return is_model_file(path, "mlp"); }

MlpFile load_mlp(const std::filesystem::path& path) {
  return load_mlp(io::read_safetensors(path), path.string());
}

MlpFile load_mlp(const io::Safetensors& st, const std::string& source) {
  const std::string config_json = model_config(st, "mlp", "an MLP model", source);
  const models::MotionMlpConfig config = model_config_from(config_json, source + " erd.config");
  std::size_t n = 1;
  const std::optional<std::string> ensemble = st.meta("erd.ensemble");
  if (ensemble) {
    const std::string what = source + " erd.ensemble";
    n = static_cast<std::size_t>(io::JsonReader(io::parse_json(*ensemble, what), what).as_index());
    ERD_CHECK(n >= 2 && n <= kMaxEnsemble, ErrorKind::kParse, source, ": erd.ensemble is ", n,
              ", expected 2 to ", kMaxEnsemble, " members");
    ERD_CHECK(!st.meta("erd.train_config"), ErrorKind::kParse, source,
              ": an ensemble file holds no training state, but it has erd.train_config");
  }
  MlpFile out;
  // Each member may hold at most its share of the file's values (checked before allocating).
  const Index bound = stored_float_values(st) / static_cast<Index>(n);
  for (std::size_t k = 0; k < n; ++k) {
    try {
      out.models.push_back(std::make_unique<models::MotionMlp>(config, bound));
    } catch (const Error& e) {
      throw Error(e.kind(), source + ": " + e.what());  // a bad configuration names the file
    }
    read_param_tensors(st, out.models.back()->params(), source,
                       ensemble ? "member" + std::to_string(k) + "." : std::string());
  }
  out.norm = read_norm_tensors(st, source);
  // A position model keeps the data's statistics for the exp-map dims it reads (mlp_values).
  ERD_CHECK(config.space == models::MlpSpace::kPositions ||
                static_cast<Index>(out.norm.used.size()) == config.dims,
            ErrorKind::kParse, source, ": ", out.norm.used.size(),
            " predicted dims in norm.dims_to_use, the model expects ", config.dims);
  read_adam_checkpoint(st, out.model().params(), source, train_config_from, out);
  return out;
}

}  // namespace erd::train
