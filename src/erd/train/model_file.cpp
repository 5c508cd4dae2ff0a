#include "erd/train/model_file.h"

#include <algorithm>
#include <span>

#include "erd/core/error.h"

namespace erd::train {

using io::JsonValue;

io::Safetensors model_file(std::string_view model, std::string config_json) {
  io::Safetensors st;
  st.metadata = {{"format", "pt"},
                 {"erd.format_version", "1"},
                 {"erd.model", std::string(model)},
                 {"erd.config", std::move(config_json)}};
  return st;
}

std::string model_config(const io::Safetensors& st, std::string_view model, std::string_view what,
                         const std::string& source) {
  ERD_CHECK(st.meta("erd.model") == std::optional<std::string>(std::string(model)),
            ErrorKind::kParse, source, ": not ", what, " file (erd.model is not \"", model, "\")");
  auto config = st.meta("erd.config");
  ERD_CHECK(config.has_value(), ErrorKind::kParse, source, ": no erd.config in the metadata");
  return std::move(*config);
}

bool is_model_file(const std::filesystem::path& path, std::string_view model) {
  return io::read_safetensors(path).meta("erd.model") ==
         std::optional<std::string>(std::string(model));
}

io::Tensor param_tensor(std::string name, std::vector<std::int64_t> shape,
                        std::span<const float> values, io::DType dtype) {
  switch (dtype) {
    case io::DType::kF32:
      return io::Tensor::f32(std::move(name), std::move(shape), values);
    case io::DType::kF16:
      return io::Tensor::f16(std::move(name), std::move(shape), values);
    case io::DType::kBF16:
      return io::Tensor::bf16(std::move(name), std::move(shape), values);
    default:
      break;
  }
  throw Error(ErrorKind::kInvalidArgument, "parameters are stored as F32, F16 or BF16, not " +
                                               std::string(io::dtype_name(dtype)));
}

void add_param_tensors(io::Safetensors& st, const nn::ParamStore& ps, io::DType dtype,
                       std::string_view prefix) {
  for (const auto& e : ps.entries()) {
    const std::span<const float> values{ps.params().data() + e.offset,
                                        static_cast<std::size_t>(e.size)};
    st.tensors.push_back(param_tensor(std::string(prefix) + e.name,
                                      {e.shape.begin(), e.shape.end()}, values, dtype));
  }
}

void read_param_tensors(const io::Safetensors& st, nn::ParamStore& ps, const std::string& source,
                        std::string_view prefix) {
  for (Index h = 0; h < static_cast<Index>(ps.entries().size()); ++h) {
    const auto& e = ps.entry(h);
    const std::string name = std::string(prefix) + e.name;
    const io::Tensor* found = st.find(name);
    ERD_CHECK(found != nullptr, ErrorKind::kNotFound, source, ": no tensor named ", name,
              ", which the configuration needs");
    const io::Tensor& t = *found;
    ERD_CHECK(t.shape == std::vector<std::int64_t>(e.shape.begin(), e.shape.end()),
              ErrorKind::kShape, source, ": ", name, " has the wrong shape for the configuration");
    const std::vector<float> v = t.as_f32();
    std::copy(v.begin(), v.end(), ps.param(h));
  }
}

Index stored_float_values(const io::Safetensors& st) {
  Index stored = 0;
  for (const io::Tensor& t : st.tensors)
    if (t.dtype == io::DType::kF32 || t.dtype == io::DType::kF16 || t.dtype == io::DType::kBF16)
      stored += t.numel();
  return stored;
}

void add_norm_tensors(io::Safetensors& st, const data::NormStats& norm) {
  const auto D = static_cast<std::int64_t>(norm.mean.size());
  st.tensors.push_back(io::Tensor::f64("norm.mean", {D}, norm.mean));
  st.tensors.push_back(io::Tensor::f64("norm.std", {D}, norm.std));
  const std::vector<std::int64_t> used(norm.used.begin(), norm.used.end());
  st.tensors.push_back(
      io::Tensor::i64("norm.dims_to_use", {static_cast<std::int64_t>(used.size())}, used));
}

data::NormStats read_norm_tensors(const io::Safetensors& st, const std::string& source) {
  data::NormStats norm;
  norm.mean = st.at("norm.mean").as_f64();
  norm.std = st.at("norm.std").as_f64();
  for (std::int64_t d : st.at("norm.dims_to_use").as_i64()) {
    ERD_CHECK(d >= 0 && d < static_cast<std::int64_t>(norm.mean.size()), ErrorKind::kParse, source,
              ": norm.dims_to_use holds ", d, ", outside the frame");
    norm.used.push_back(d);
  }
  for (Index d = 0; d < static_cast<Index>(norm.mean.size()); ++d) {
    if (std::find(norm.used.begin(), norm.used.end(), d) == norm.used.end())
      norm.ignored.push_back(d);
  }
  return norm;
}

void add_adam_tensors(io::Safetensors& st, const nn::Adam& adam) {
  for (const auto& [name, buffer] :
       {std::pair{"optim.adam_m", &adam.m}, std::pair{"optim.adam_v", &adam.v}}) {
    if (!buffer->empty())
      st.tensors.push_back(
          io::Tensor::f32(name, {static_cast<std::int64_t>(buffer->size())}, *buffer));
  }
}

void read_adam_tensors(const io::Safetensors& st, nn::Adam& adam, Index size,
                       const std::string& source) {
  for (auto [name, buffer] :
       {std::pair{"optim.adam_m", &adam.m}, std::pair{"optim.adam_v", &adam.v}}) {
    if (const io::Tensor* t = st.find(name)) {
      const std::vector<float> v = t->as_f32();
      ERD_CHECK(static_cast<Index>(v.size()) == size, ErrorKind::kShape, source, ": ", name,
                " has ", v.size(), " values, the model ", size);
      buffer->assign(v.begin(), v.end());
    }
  }
}

void add_adam_train_state(io::Safetensors& st, long long iteration, const nn::Adam& adam,
                          const nn::ParamStore& params) {
  st.metadata.emplace_back(
      "erd.train_state",
      io::to_json(JsonValue::object({{"iteration", JsonValue::integer(iteration)},
                                     {"adam_t", JsonValue::integer(adam.t)},
                                     {"param_layout", JsonValue::string(params.layout())}})));
  add_adam_tensors(st, adam);
}

void check_param_layout(const io::JsonReader& train_state, const nn::ParamStore& params,
                        const std::string& source) {
  const std::optional<io::JsonReader> saved = train_state.find("param_layout");
  if (!saved) return;
  const std::string& layout = saved->as_string();
  ERD_CHECK(layout == params.layout(), ErrorKind::kInvalidArgument, source,
            ": its optimiser state was saved for the parameters in another order (layout ", layout,
            "; this build's is ", params.layout(),
            "), so it cannot resume: every moment would land on the wrong parameter. Start a "
            "new run, or --init from it (parameters are read by name)");
}

JsonValue read_train_state(const io::Safetensors& st, const nn::ParamStore& params,
                           const std::string& source) {
  const auto sj = st.meta("erd.train_state");
  ERD_CHECK(sj.has_value(), ErrorKind::kParse, source,
            ": erd.train_config without erd.train_state");
  JsonValue s = io::parse_json(*sj, source + " erd.train_state");
  check_param_layout(io::JsonReader(s, source + " erd.train_state"), params, source);
  return s;
}

long long read_adam_train_state(const io::Safetensors& st, nn::Adam& adam,
                                const nn::ParamStore& params, const std::string& source) {
  const JsonValue s = read_train_state(st, params, source);
  const io::JsonReader state(s, source + " erd.train_state");
  adam.t = state.index("adam_t");
  read_adam_tensors(st, adam, params.size(), source);
  return state.index("iteration");
}

JsonValue schedule_drops_json(const nn::StepSchedule& schedule) {
  JsonValue::Array drops;
  for (const auto& [it, f] : schedule.boundaries)
    drops.push_back(JsonValue::array({JsonValue::integer(it), JsonValue::number(f)}));
  return JsonValue::array(std::move(drops));
}

nn::StepSchedule schedule_from(const io::JsonReader& train_config) {
  return {train_config.number("lr"), iteration_pairs_from(train_config.member("lr_drops"))};
}

std::uint64_t seed_from(const io::JsonReader& train_config) {
  return train_config.member("seed").value().as_uint64().value_or(1);
}

std::vector<std::pair<long long, double>> iteration_pairs_from(const io::JsonReader& pairs) {
  std::vector<std::pair<long long, double>> out;
  for (const io::JsonReader& p : pairs.as_array()) {
    const std::vector<io::JsonReader> pair = p.as_array();
    if (pair.size() < 2) p.fail("an [iteration, value] pair");
    out.emplace_back(pair[0].as_index(), pair[1].as_double());
  }
  return out;
}

}  // namespace erd::train
