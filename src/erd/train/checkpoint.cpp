#include "erd/train/checkpoint.h"

#include "erd/core/error.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"

namespace erd::train {
namespace {

using io::JsonValue;

JsonValue dense_json(const std::vector<models::DenseSpec>& layers) {
  JsonValue::Array out;
  for (const auto& d : layers) {
    out.push_back(JsonValue::object(
        {{"size", JsonValue::integer(d.size)}, {"relu", JsonValue::boolean(d.relu)}}));
  }
  return JsonValue::array(std::move(out));
}

std::vector<models::DenseSpec> dense_from(const io::JsonReader& layers) {
  std::vector<models::DenseSpec> out;
  for (const io::JsonReader& d : layers.as_array())
    out.push_back({d.index("size"), d.boolean("relu")});
  return out;
}

std::string lstm_bias_hh_name(const std::string& bias_ih) {
  std::string s = bias_ih;
  s.replace(s.find("bias_ih"), 7, "bias_hh");
  return s;
}

}  // namespace

std::string config_to_json(const models::ErdConfig& c) {
  JsonValue::Array lstm;
  for (Index h : c.lstm) lstm.push_back(JsonValue::integer(h));
  return io::to_json(JsonValue::object({
      {"name", JsonValue::string(c.name)},
      {"input_dims", JsonValue::integer(c.input_dims)},
      {"encoder", dense_json(c.encoder)},
      {"lstm", JsonValue::array(std::move(lstm))},
      {"skip_input", JsonValue::boolean(c.skip_input)},
      {"skip_output", JsonValue::boolean(c.skip_output)},
      {"peepholes", JsonValue::boolean(c.peepholes)},
      {"decoder", dense_json(c.decoder)},
      {"output", JsonValue::string(c.output == models::OutputKind::kGmm ? "gmm" : "euclidean")},
      {"gmm_components", JsonValue::integer(c.gmm.components)},
      {"gmm_variance_pad", JsonValue::number(c.gmm.variance_pad)},
      {"init_scale", JsonValue::number(c.init_scale)},
      {"recurrent_clip", JsonValue::number(c.recurrent_clip)},
      {"bptt_truncate", JsonValue::integer(c.bptt_truncate)},
  }));
}

models::ErdConfig config_from_json(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  models::ErdConfig c;
  c.name = r.string("name");
  c.input_dims = r.index("input_dims");
  c.encoder = dense_from(r.member("encoder"));
  c.lstm.clear();
  for (const io::JsonReader& h : r.array("lstm")) c.lstm.push_back(h.as_index());
  c.skip_input = r.boolean("skip_input");
  c.skip_output = r.boolean("skip_output");
  c.peepholes = r.boolean("peepholes");
  c.decoder = dense_from(r.member("decoder"));
  const std::string& output = r.string("output");
  ERD_CHECK(output == "gmm" || output == "euclidean", ErrorKind::kParse, source,
            ": unknown output \"", output, "\"");
  c.output = output == "gmm" ? models::OutputKind::kGmm : models::OutputKind::kEuclidean;
  c.gmm.components = r.index("gmm_components");
  c.gmm.variance_pad = r.number("gmm_variance_pad");
  c.init_scale = r.number("init_scale");
  c.recurrent_clip = r.number("recurrent_clip");
  // Files written before truncation existed trained with full BPTT.
  c.bptt_truncate = r.index_or("bptt_truncate", 0);
  return c;
}

std::string train_config_to_json(const TrainConfig& t) {
  JsonValue::Array noise;
  for (const auto& [it, s] : t.noise)
    noise.push_back(JsonValue::array({JsonValue::integer(it), JsonValue::number(s)}));
  JsonValue::Object members = {
      {"window_length", JsonValue::integer(t.windows.length)},
      {"window_first", JsonValue::integer(t.windows.first)},
      {"window_stride", JsonValue::integer(t.windows.stride)},
      {"batch", JsonValue::integer(t.batch)},
      {"iterations", JsonValue::integer(t.iterations)},
      {"optimizer", JsonValue::string(t.optimizer)},
      {"momentum", JsonValue::number(t.momentum)},
      {"lr", JsonValue::number(t.lr.base)},
      {"lr_drops", schedule_drops_json(t.lr)},
      {"clip", JsonValue::number(t.clip)},
      {"noise", JsonValue::array(std::move(noise))},
      {"seed", JsonValue::integer(static_cast<std::int64_t>(t.seed))},
  };
  // Only a fine-tune names its start, so that the files of earlier runs read the same.
  if (!t.init.empty()) members.emplace_back("init", JsonValue::string(t.init));
  // Likewise the posture jitter: files without it trained without it.
  if (t.posture_jitter > 0.0) {
    members.emplace_back("posture_jitter", JsonValue::number(t.posture_jitter));
  }
  if (t.ac_condition > 0) {
    members.emplace_back("auto_condition", JsonValue::array({JsonValue::integer(t.ac_ground_truth),
                                                             JsonValue::integer(t.ac_condition)}));
  }
  return io::to_json(JsonValue::object(std::move(members)));
}

TrainConfig train_config_from_json(const std::string& json, const std::string& source) {
  const JsonValue v = io::parse_json(json, source);
  const io::JsonReader r(v, source);
  TrainConfig t;
  t.windows.length = r.index("window_length");
  t.windows.first = r.index("window_first");
  t.windows.stride = r.index("window_stride");
  read_run_members(r, t);
  t.optimizer = r.string("optimizer");
  t.momentum = r.number("momentum");
  t.clip = r.number("clip");
  t.noise = iteration_pairs_from(r.member("noise"));
  // Only a fine-tune names its start, and only runs with posture jitter or auto-conditioning
  // record those (train_config_to_json).
  t.init = r.string_or("init", t.init);
  t.posture_jitter = r.number_or("posture_jitter", t.posture_jitter);
  if (const std::optional<io::JsonReader> a = r.find("auto_condition")) {
    const std::vector<io::JsonReader> steps = a->as_array();
    ERD_CHECK(steps.size() == 2, ErrorKind::kParse, source,
              ": auto_condition must be [ground truth steps, conditioned steps]");
    t.ac_ground_truth = steps[0].as_index();
    t.ac_condition = steps[1].as_index();
  }
  return t;
}

void save_model(const std::filesystem::path& path, const models::ErdModel& model,
                const data::NormStats& norm, const CheckpointExtras& extras) {
  io::Safetensors st = model_file(model.config().name, config_to_json(model.config()));
  st.metadata.emplace_back(
      "erd.representation",
      R"({"fps":25,"units":"mm","root":"h36m_delta6","exp_map_convention":"row"})");
  if (!extras.provenance.empty()) st.metadata.emplace_back("erd.provenance", extras.provenance);
  const nn::ParamStore& ps = model.params();
  add_param_tensors(st, ps, extras.dtype);
  // PyTorch's LSTM has two biases; erd keeps one, so the second is written as zeros.
  for (const auto& e : ps.entries()) {
    if (e.name.find("lstm.bias_ih_l") != 0) continue;
    const std::vector<float> zeros(static_cast<std::size_t>(e.size), 0.0f);
    st.tensors.push_back(param_tensor(lstm_bias_hh_name(e.name), {e.shape.begin(), e.shape.end()},
                                      zeros, extras.dtype));
  }
  add_norm_tensors(st, norm);
  if (const Trainer* tr = extras.trainer) {
    const TrainState& s = tr->state();
    st.metadata.emplace_back("erd.train_config", train_config_to_json(tr->config()));
    st.metadata.emplace_back(
        "erd.train_state",
        io::to_json(JsonValue::object({{"iteration", JsonValue::integer(s.iteration)},
                                       {"epoch", JsonValue::integer(s.epoch)},
                                       {"position", JsonValue::integer(s.position)},
                                       {"epoch_lr", JsonValue::number(s.epoch_lr)},
                                       {"epoch_noise", JsonValue::number(s.epoch_noise)},
                                       {"adam_t", JsonValue::integer(tr->adam().t)},
                                       {"param_layout", JsonValue::string(ps.layout())}})));
    auto add_buffer = [&](const char* name, const FloatBuffer& b) {
      if (!b.empty())
        st.tensors.push_back(io::Tensor::f32(name, {static_cast<std::int64_t>(b.size())}, b));
    };
    add_buffer("optim.sgd_velocity", tr->sgd().velocity);
    add_buffer("optim.adam_m", tr->adam().m);
    add_buffer("optim.adam_v", tr->adam().v);
  }
  io::write_safetensors(path, st);
}

LoadedModel load_model(const std::filesystem::path& path) {
  return load_model(io::read_safetensors(path), path.string());
}

LoadedModel load_model(const io::Safetensors& st, const std::string& source) {
  const auto config_json = st.meta("erd.config");
  ERD_CHECK(config_json.has_value(), ErrorKind::kParse, source,
            ": not an erd model file (no erd.config in the metadata)");
  // The configuration is outside input: it may not ask for more parameters than the file
  // holds float values (checked before the model allocates anything).
  LoadedModel out;
  out.model = std::make_unique<models::ErdModel>(
      config_from_json(*config_json, source + " erd.config"), stored_float_values(st));
  nn::ParamStore& ps = out.model->params();
  read_param_tensors(st, ps, source);
  // A PyTorch file's second LSTM bias is summed into erd's one.
  for (Index h = 0; h < static_cast<Index>(ps.entries().size()); ++h) {
    const auto& e = ps.entry(h);
    if (e.name.find("lstm.bias_ih_l") != 0) continue;
    if (const io::Tensor* hh = st.find(lstm_bias_hh_name(e.name))) {
      const std::vector<float> b = hh->as_f32();
      ERD_CHECK(static_cast<Index>(b.size()) == e.size, ErrorKind::kShape, source, ": ", hh->name,
                " has the wrong size");
      float* v = ps.param(h);
      for (std::size_t k = 0; k < b.size(); ++k) v[k] += b[k];
    }
  }
  out.norm = read_norm_tensors(st, source);
  ERD_CHECK(static_cast<Index>(out.norm.used.size()) == out.model->config().input_dims,
            ErrorKind::kParse, source, ": ", out.norm.used.size(), " used dims, the model expects ",
            out.model->config().input_dims);
  out.provenance = st.meta("erd.provenance").value_or("");
  if (const auto tc = st.meta("erd.train_config")) {
    out.train_config = train_config_from_json(*tc, source + " erd.train_config");
    const JsonValue s = read_train_state(st, ps, source);
    const io::JsonReader r(s, source + " erd.train_state");
    // The counters must be present, but one that is not an unsigned integer reads as 0.
    const auto counter = [&](std::string_view key) {
      return r.member(key).value().as_uint64().value_or(0);
    };
    TrainState state;
    state.iteration = static_cast<long long>(counter("iteration"));
    state.epoch = static_cast<Index>(counter("epoch"));
    state.position = static_cast<Index>(counter("position"));
    state.epoch_lr = r.number("epoch_lr");
    state.epoch_noise = r.number("epoch_noise");
    out.train_state = state;
    out.adam.t = static_cast<long long>(counter("adam_t"));
    auto buffer = [&](const char* name, FloatBuffer& b) {
      if (const io::Tensor* t = st.find(name)) {
        const std::vector<float> v = t->as_f32();
        ERD_CHECK(static_cast<Index>(v.size()) == ps.size(), ErrorKind::kShape, source, ": ", name,
                  " has ", v.size(), " values, the model ", ps.size());
        b.assign(v.begin(), v.end());
      }
    };
    buffer("optim.sgd_velocity", out.sgd.velocity);
    buffer("optim.adam_m", out.adam.m);
    buffer("optim.adam_v", out.adam.v);
  }
  return out;
}

}  // namespace erd::train
