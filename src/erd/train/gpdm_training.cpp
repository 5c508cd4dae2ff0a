#include "erd/train/gpdm_training.h"

#include <algorithm>

#include "erd/core/error.h"
#include "erd/data/training_set.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/train/model_file.h"

namespace erd::train {
namespace {

std::vector<std::int64_t> shape(std::initializer_list<Index> dims) {
  return {dims.begin(), dims.end()};
}

}  // namespace

GpdmSubset build_gpdm_subset(const data::H36mDataset& dataset, const GpdmSubsetSpec& spec,
                             ProgressSink& progress) {
  ERD_CHECK(spec.frames >= 3 && spec.start >= 0, ErrorKind::kInvalidArgument,
            "GPDM subset: need frames >= 3 and start >= 0, got frames ", spec.frames, ", start ",
            spec.start);
  data::TrainingSetSpec ts;
  ts.actions = spec.actions;
  ts.both_phases = false;
  const data::TrainingSet set = data::build_training_set(dataset, ts, progress);
  GpdmSubset out;
  out.missing = set.missing;
  std::vector<Frames> crops;
  for (std::size_t k = 0; k < set.streams.size(); ++k) {
    const Frames& s = set.streams[k];
    ERD_CHECK(s.rows() >= spec.start + spec.frames, ErrorKind::kInvalidArgument,
              "GPDM subset: ", set.stream_names[k], " has ", s.rows(),
              " frames at 25 fps, fewer than start ", spec.start, " + ", spec.frames);
    crops.push_back(s.slice_rows(spec.start, spec.frames));
    out.names.push_back(set.stream_names[k] + " [" + std::to_string(spec.start) + ", " +
                        std::to_string(spec.start + spec.frames) + ")");
  }
  std::vector<const Frames*> ptrs;
  ptrs.reserve(crops.size());
  for (const Frames& c : crops) ptrs.push_back(&c);
  out.norm = data::compute_norm_stats(ptrs);
  const auto D = static_cast<Index>(out.norm.used.size());
  for (const Frames& c : crops) {
    Frames used(c.rows(), D);
    for (Index t = 0; t < c.rows(); ++t)
      for (Index d = 0; d < D; ++d) used(t, d) = c(t, out.norm.used[static_cast<std::size_t>(d)]);
    out.sequences.push_back(std::move(used));
  }
  return out;
}

void save_gpdm(const std::filesystem::path& path, const baselines::Gpdm& model,
               const baselines::GpdmFitState& fit, const data::NormStats& norm,
               const std::vector<std::string>& sequence_names) {
  using io::JsonValue;
  const baselines::GpdmState& s = model.state();
  const baselines::GpdmConfig& c = model.config();
  io::JsonValue::Array names;
  for (const auto& n : sequence_names) names.push_back(JsonValue::string(n));
  io::Safetensors st = model_file(
      "gpdm",
      io::to_json(JsonValue::object({{"latent_dims", JsonValue::integer(c.latent_dims)},
                                     {"second_order", JsonValue::boolean(c.second_order)},
                                     {"balance", JsonValue::number(c.balance)},
                                     {"w_variance", JsonValue::number(c.w_variance)},
                                     {"outer_iterations", JsonValue::integer(c.outer_iterations)},
                                     {"cycles", JsonValue::integer(c.cycles)},
                                     {"map_restarts", JsonValue::integer(c.map_restarts)}})));
  st.metadata.emplace_back("erd.sequences", io::to_json(JsonValue::array(std::move(names))));
  st.tensors.push_back(io::Tensor::f64("gpdm.Y", shape({s.N, s.D}), s.Y));
  st.tensors.push_back(io::Tensor::f64("gpdm.X", shape({s.N, s.q}), s.X));
  st.tensors.push_back(io::Tensor::f64("gpdm.mean", shape({s.D}), model.mean()));
  st.tensors.push_back(io::Tensor::f64("gpdm.w", shape({s.D}), s.w));
  st.tensors.push_back(io::Tensor::f64(
      "gpdm.log_theta", shape({3}), std::vector<double>(s.log_theta.begin(), s.log_theta.end())));
  st.tensors.push_back(io::Tensor::f64(
      "gpdm.log_alpha", shape({4}), std::vector<double>(s.log_alpha.begin(), s.log_alpha.end())));
  st.tensors.push_back(
      io::Tensor::i64("gpdm.starts", shape({static_cast<Index>(s.starts.size())}),
                      std::vector<std::int64_t>(s.starts.begin(), s.starts.end())));
  // The fit state as numbers, so that a resumed fit compares with the exact last value.
  st.tensors.push_back(io::Tensor::f64(
      "gpdm.fit_state", shape({4}),
      std::vector<double>{static_cast<double>(fit.outer), static_cast<double>(fit.cycles),
                          fit.last_value, fit.settled ? 1.0 : 0.0}));
  add_norm_tensors(st, norm);
  io::write_safetensors(path, st);
}

GpdmFile load_gpdm(const std::filesystem::path& path) {
  return load_gpdm(io::read_safetensors(path), path.string());
}

GpdmFile load_gpdm(const io::Safetensors& st, const std::string& source) {
  const std::string what = source + " erd.config";
  const io::JsonValue cfg = io::parse_json(model_config(st, "gpdm", "a GPDM model", source), what);
  const io::JsonReader r(cfg, what);
  baselines::GpdmConfig c;
  c.latent_dims = r.index("latent_dims");
  c.second_order = r.boolean("second_order");
  c.balance = r.number("balance");
  c.w_variance = r.number("w_variance");
  c.outer_iterations = r.index("outer_iterations");
  c.cycles = r.index("cycles");
  c.map_restarts = r.index("map_restarts");

  auto tensor = [&](const char* name, const std::vector<std::int64_t>& expected) {
    const io::Tensor& t = st.at(name);
    ERD_CHECK(t.shape == expected, ErrorKind::kShape, source, ": ", name, " has the wrong shape");
    return t.as_f64();
  };
  const io::Tensor& x = st.at("gpdm.X");
  const io::Tensor& y = st.at("gpdm.Y");
  ERD_CHECK(x.shape.size() == 2 && y.shape.size() == 2 && x.shape[0] == y.shape[0] &&
                x.shape[1] == c.latent_dims,
            ErrorKind::kShape, source, ": gpdm.X and gpdm.Y do not fit each other and the config");
  baselines::GpdmState s;
  s.N = y.shape[0];
  s.D = y.shape[1];
  s.q = c.latent_dims;
  s.Y = y.as_f64();
  s.X = x.as_f64();
  s.w = tensor("gpdm.w", {s.D});
  const auto lt = tensor("gpdm.log_theta", {3});
  const auto la = tensor("gpdm.log_alpha", {4});
  std::copy(lt.begin(), lt.end(), s.log_theta.begin());
  std::copy(la.begin(), la.end(), s.log_alpha.begin());
  for (std::int64_t v : st.at("gpdm.starts").as_i64()) s.starts.push_back(v);
  std::vector<double> mean = tensor("gpdm.mean", {s.D});
  const auto fs = tensor("gpdm.fit_state", {4});

  GpdmFile out;
  out.model = std::make_unique<baselines::Gpdm>(std::move(s), std::move(mean), c);
  out.fit = {static_cast<Index>(fs[0]), static_cast<Index>(fs[1]), fs[2], fs[3] != 0.0};
  out.norm = read_norm_tensors(st, source);
  ERD_CHECK(static_cast<Index>(out.norm.used.size()) == out.model->state().D, ErrorKind::kParse,
            source, ": norm.dims_to_use does not match the model's ", out.model->state().D,
            " dims");
  if (const auto seqs = st.meta("erd.sequences")) {
    const io::JsonValue v = io::parse_json(*seqs, source + " erd.sequences");
    if (v.is_array())
      for (const auto& n : v.as_array())
        if (n.is_string()) out.sequence_names.push_back(n.as_string());
  }
  return out;
}

Frames gpdm_predict_frames(const GpdmFile& gpdm, const Frames& observed, Index n_future,
                           baselines::GpdmConditioning mode) {
  const auto dims = static_cast<Index>(gpdm.norm.mean.size());
  ERD_CHECK(observed.cols() == dims, ErrorKind::kShape, "GPDM: observed frames have ",
            observed.cols(), " dims, expected ", dims);
  const auto D = static_cast<Index>(gpdm.norm.used.size());
  Frames used(observed.rows(), D);
  for (Index t = 0; t < observed.rows(); ++t)
    for (Index d = 0; d < D; ++d)
      used(t, d) = observed(t, gpdm.norm.used[static_cast<std::size_t>(d)]);
  const Frames pred = gpdm.model->predict(used, n_future, mode);
  Frames out(n_future, dims);
  for (Index t = 0; t < n_future; ++t) {
    for (Index d : gpdm.norm.ignored)
      out(t, d) = static_cast<float>(gpdm.norm.mean[static_cast<std::size_t>(d)]);
    for (Index d = 0; d < D; ++d) out(t, gpdm.norm.used[static_cast<std::size_t>(d)]) = pred(t, d);
  }
  return out;
}

}  // namespace erd::train
