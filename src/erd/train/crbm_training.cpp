#include "erd/train/crbm_training.h"

#include <algorithm>

#include "erd/core/error.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/train/model_file.h"

namespace erd::train {
namespace {

constexpr const char* kParamNames[] = {"crbm.W", "crbm.A", "crbm.B", "crbm.b", "crbm.c"};
constexpr const char* kIncrementNames[] = {"crbm.dW", "crbm.dA", "crbm.dB", "crbm.db", "crbm.dc"};

std::vector<std::vector<float>*> params_of(baselines::Crbm& m) {
  return {&m.W(), &m.A(), &m.B(), &m.b(), &m.c()};
}

}  // namespace

void save_crbm(const std::filesystem::path& path, baselines::Crbm& model,
               const data::NormStats& norm, Index epochs_done, std::uint64_t seed,
               const std::string& provenance) {
  using io::JsonValue;
  const auto& c = model.config();
  io::Safetensors st = model_file(
      "crbm", io::to_json(JsonValue::object({{"dims", JsonValue::integer(model.dims())},
                                             {"hidden", JsonValue::integer(c.hidden)},
                                             {"order", JsonValue::integer(c.order)},
                                             {"learning_rate", JsonValue::number(c.learning_rate)},
                                             {"weight_decay", JsonValue::number(c.weight_decay)},
                                             {"momentum", JsonValue::number(c.momentum)},
                                             {"batch", JsonValue::integer(c.batch)},
                                             {"gibbs", JsonValue::integer(c.gibbs)}})));
  st.metadata.emplace_back("erd.train_state",
                           io::to_json(JsonValue::object(
                               {{"epochs", JsonValue::integer(epochs_done)},
                                {"seed", JsonValue::integer(static_cast<std::int64_t>(seed))}})));
  if (!provenance.empty()) st.metadata.emplace_back("erd.provenance", provenance);
  const auto params = params_of(model);
  const auto incs = model.increments();
  for (std::size_t k = 0; k < params.size(); ++k) {
    st.tensors.push_back(io::Tensor::f32(
        kParamNames[k], {static_cast<std::int64_t>(params[k]->size())}, *params[k]));
    st.tensors.push_back(io::Tensor::f32(kIncrementNames[k],
                                         {static_cast<std::int64_t>(incs[k]->size())}, *incs[k]));
  }
  add_norm_tensors(st, norm);
  io::write_safetensors(path, st);
}

CrbmFile load_crbm(const std::filesystem::path& path) {
  return load_crbm(io::read_safetensors(path), path.string());
}

CrbmFile load_crbm(const io::Safetensors& st, const std::string& source) {
  const std::string what = source + " erd.config";
  const io::JsonValue cfg = io::parse_json(model_config(st, "crbm", "a CRBM model", source), what);
  const io::JsonReader r(cfg, what);
  baselines::CrbmConfig c;
  c.hidden = r.index("hidden");
  c.order = r.index("order");
  c.learning_rate = r.number("learning_rate");
  c.weight_decay = r.number("weight_decay");
  c.momentum = r.number("momentum");
  c.batch = r.index("batch");
  c.gibbs = r.index("gibbs");
  // Sizes from the configuration must match the stored W before anything is allocated.
  const Index dims = r.index("dims");
  const std::int64_t w_size = st.at("crbm.W").numel();
  const auto dd = static_cast<double>(dims), hd = static_cast<double>(c.hidden),
             nd = static_cast<double>(c.order);
  ERD_CHECK(dims > 0 && c.hidden > 0 && c.order > 0 && hd * dd == static_cast<double>(w_size) &&
                dd * nd * dd == static_cast<double>(st.at("crbm.A").numel()) &&
                hd * nd * dd == static_cast<double>(st.at("crbm.B").numel()),
            ErrorKind::kShape, source, ": erd.config (dims ", dims, ", hidden ", c.hidden,
            ", order ", c.order, ") does not match the stored crbm.W, crbm.A, crbm.B");
  Rng unused(0);
  CrbmFile out;
  out.model = std::make_unique<baselines::Crbm>(dims, c, unused);
  const auto params = params_of(*out.model);
  const auto incs = out.model->increments();
  for (std::size_t k = 0; k < params.size(); ++k) {
    for (auto [target, name] :
         {std::pair{params[k], kParamNames[k]}, std::pair{incs[k], kIncrementNames[k]}}) {
      const std::vector<float> v = st.at(name).as_f32();
      ERD_CHECK(v.size() == target->size(), ErrorKind::kShape, source, ": ", name, " has ",
                v.size(), " values, expected ", target->size());
      *target = v;
    }
  }
  out.norm = read_norm_tensors(st, source);
  ERD_CHECK(static_cast<Index>(out.norm.used.size()) == out.model->dims(), ErrorKind::kParse,
            source, ": norm.dims_to_use does not match the model");
  // Files from before the training state was recorded have none: no epochs, seed 1.
  const std::string state_what = source + " erd.train_state";
  const io::JsonValue state = io::parse_json(st.meta("erd.train_state").value_or("{}"), state_what);
  const io::JsonReader sr(state, state_what);
  out.epochs_done = sr.index_or("epochs", out.epochs_done);
  out.seed = static_cast<std::uint64_t>(sr.index_or("seed", static_cast<std::int64_t>(out.seed)));
  out.provenance = st.meta("erd.provenance").value_or("");
  return out;
}

}  // namespace erd::train
