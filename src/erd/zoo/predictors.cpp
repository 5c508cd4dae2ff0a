#include "erd/zoo/predictors.h"

#include <algorithm>
#include <memory>

#include "erd/baselines/constant_velocity.h"
#include "erd/baselines/ngram.h"
#include "erd/baselines/zero_velocity.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/core/rng.h"
#include "erd/data/training_set.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/io/table.h"
#include "erd/kinematics/inverse_kinematics.h"
#include "erd/kinematics/positions.h"
#include "erd/train/checkpoint.h"
#include "erd/train/crbm_training.h"
#include "erd/train/gpdm_training.h"
#include "erd/train/mlp_training.h"

namespace erd::zoo {
namespace {

// FNV-1a over the bytes of the frames' values: a key for a window's random stream.
std::uint64_t fnv1a(const Frames& frames) {
  std::uint64_t h = 1469598103934665603ull;
  const auto values = frames.values();
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size() * sizeof(float); ++i) {
    h ^= bytes[i];
    h *= 1099511628211ull;
  }
  return h;
}

// The 6-gram's database (docs/spec/baselines.md 3 and 5): training subjects of the standard split,
// both 25 fps phases of every file as separate sequences, un-normalised; features are the
// joint dims that vary over the raw training frames.
MadePredictor make_ngram(const data::H36mDataset& dataset, const PredictorOptions& options,
                         ProgressSink& progress) {
  data::TrainingSetSpec spec;
  if (options.ngram_train == "all") {
    spec.actions = data::parse_actions("all");
  } else {
    ERD_CHECK(options.ngram_train == "paper", ErrorKind::kInvalidArgument,
              "--ngram-train: expected \"paper\" (walking, eating, smoking) or \"all\", got \"",
              options.ngram_train, "\"");
  }
  spec.drop_test_duplicates = !options.keep_test_duplicates;
  data::TrainingSet set = data::build_training_set(dataset, spec, progress);
  std::vector<std::string> notes;
  if (!set.excluded.empty()) {
    notes.push_back(
        "6-gram: training files identical to subject-5 test files were left out of the database: " +
        join_commas(set.excluded) + " (--keep-test-duplicates keeps them)");
  }
  const auto features = baselines::ngram_feature_dims(set.norm);
  auto ngram = std::make_shared<baselines::NGram>(std::move(set.streams), features,
                                                  baselines::NGramConfig{options.ngram_window});
  // Only the paper's setting (N = 6, walking/eating/smoking) is what its Table 1 reports.
  std::string label = std::to_string(options.ngram_window) + "-gram";
  const bool paper = options.ngram_window == 6 && options.ngram_train == "paper";
  if (options.ngram_train == "all") label += " (all actions)";
  return {[ngram](const Frames& observed, Index n_future) {
            return ngram->predict(observed, n_future);
          },
          label, paper ? "6-gram" : "", std::move(notes)};
}

}  // namespace

eval::Predictor model_predictor(models::ErdModel& model, const data::NormStats& norm,
                                double temperature, std::uint64_t seed, double variance_temperature,
                                double feedback_noise) {
  eval::BatchPredictor batch =
      model_batch_predictor(model, norm, temperature, seed, variance_temperature, feedback_noise);
  return [batch](const Frames& observed, Index n_future) {
    return std::move(batch({&observed, 1}, n_future).front());
  };
}

eval::BatchPredictor model_batch_predictor(models::ErdModel& model, const data::NormStats& norm,
                                           double temperature, std::uint64_t seed,
                                           double variance_temperature, double feedback_noise) {
  const bool sample = temperature > 0.0 && model.config().output == models::OutputKind::kGmm;
  const nn::GmmTemperature t(sample ? temperature : 1.0, !sample ? 1.0
                                                         : variance_temperature >= 0
                                                             ? variance_temperature
                                                             : temperature);
  return [&model, &norm, sample, t, seed, feedback_noise](std::span<const Frames> observed,
                                                          Index n_future) {
    std::vector<Frames> in;
    in.reserve(observed.size());
    for (const Frames& o : observed) in.push_back(data::normalize(o, norm));
    std::vector<Rng> rngs;
    std::vector<Rng*> pointers;
    if (sample || feedback_noise > 0.0) {
      for (std::size_t i = 0; i < in.size(); ++i) {
        rngs.push_back(Rng(seed).split("sample").split(std::to_string(i)));
      }
      for (Rng& r : rngs) pointers.push_back(&r);
    }
    std::vector<Frames> out = model.generate_batch(
        in, n_future, sample ? models::GmmDecode::kSample : models::GmmDecode::kMostProbableMean,
        pointers, t, feedback_noise);
    for (Frames& f : out) f = data::unnormalize(f, norm);
    return out;
  };
}

std::vector<std::string> trained_actions(const std::string& provenance, const std::string& source) {
  if (provenance.empty()) return {};
  const io::JsonValue v = io::parse_json(provenance, source + " (erd.provenance)");
  const io::JsonValue* actions = v.find("actions");
  // A model trained on a --store records "": its actions are not Human3.6M's.
  if (actions == nullptr || !actions->is_string() || actions->as_string().empty()) return {};
  std::vector<std::string> out = data::parse_actions(actions->as_string());
  if (out.size() == data::parse_actions("all").size()) out.clear();
  return out;
}

std::vector<std::string> actions_of_sequences(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    // "S1/walking_1 (even) [16, 116)": the action is between the slash and the last
    // underscore of the first word.
    const std::string file = n.substr(0, n.find(' '));
    const std::size_t slash = file.find('/'), underscore = file.rfind('_');
    if (slash == std::string::npos || underscore == std::string::npos || underscore <= slash + 1)
      continue;
    const std::string action = file.substr(slash + 1, underscore - slash - 1);
    if (std::find(out.begin(), out.end(), action) == out.end()) out.push_back(action);
  }
  if (out.size() == data::parse_actions("all").size()) out.clear();
  return out;
}

std::optional<std::string> unseen_actions_note(const MadePredictor& made,
                                               const std::vector<std::string>& evaluated) {
  if (made.trained_on.empty()) return std::nullopt;
  std::vector<std::string> unseen;
  for (const auto& a : evaluated) {
    if (std::find(made.trained_on.begin(), made.trained_on.end(), a) == made.trained_on.end())
      unseen.push_back(a);
  }
  if (unseen.empty()) return std::nullopt;
  return made.label + " was trained on " + join_commas(made.trained_on) + " only; its rows of " +
         join_commas(unseen) + ", and the means that include them, are of actions it never saw";
}

std::vector<std::string> predictor_names() {
  return {"zero-velocity", "constant-velocity", "6-gram"};
}

std::vector<std::string> parse_models(std::string_view list) {
  const auto names = predictor_names();
  if (list == "all") return names;
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name(list.substr(start, comma - start));
    const bool model_file = name.ends_with(".safetensors");
    ERD_CHECK(model_file || std::find(names.begin(), names.end(), name) != names.end(),
              ErrorKind::kInvalidArgument, "unknown model \"", name,
              "\"; expected \"all\" or a comma-separated list of: zero-velocity, "
              "constant-velocity, 6-gram, or model files (*.safetensors)");
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    start = comma + 1;
  }
  return out;
}

MadePredictor make_predictor(std::string_view name, const data::H36mDataset* dataset,
                             const PredictorOptions& options, ProgressSink& progress) {
  if (name == "zero-velocity")
    return {baselines::zero_velocity_predict, "zero-velocity", "zero-velocity", {}};
  if (name == "constant-velocity")
    return {baselines::constant_velocity_predict, "constant-velocity", "", {}};
  if (name == "6-gram") {
    ERD_CHECK(dataset != nullptr, ErrorKind::kInvalidArgument,
              "the 6-gram searches the Human3.6M training files and cannot run on a --store");
    return make_ngram(*dataset, options, progress);
  }
  const std::optional<std::string> kind_of_file =
      name.ends_with(".safetensors") ? io::read_safetensors(std::string(name)).meta("erd.model")
                                     : std::nullopt;
  // The video networks read images, not motion: they are scored by erd video-eval.
  ERD_CHECK(kind_of_file != std::optional<std::string>("pose-cnn") &&
                kind_of_file != std::optional<std::string>("video-erd"),
            ErrorKind::kInvalidArgument, name, " is a video model (", kind_of_file.value_or(""),
            ": it reads images of a person, not motion); score it with erd video-eval, and give "
            "this command a motion model (erd, erd-gmm, lstm3lr, mlp, crbm, gpdm or a baseline)");
  if (kind_of_file == std::optional<std::string>("gpdm")) {
    ERD_CHECK(options.gpdm_conditioning == "map" || options.gpdm_conditioning == "nearest",
              ErrorKind::kInvalidArgument, "--gpdm-conditioning: expected map or nearest, got \"",
              options.gpdm_conditioning, "\"");
    auto gpdm = std::make_shared<train::GpdmFile>(train::load_gpdm(std::string(name)));
    ERD_CHECK(gpdm->model->fit_finished(gpdm->fit), ErrorKind::kInvalidArgument, name,
              ": the GPDM fit has not finished (", gpdm->fit.outer, " of ",
              gpdm->model->config().outer_iterations,
              " outer iterations); resume it with erd train --model gpdm --resume");
    const bool map = options.gpdm_conditioning == "map";
    const auto mode =
        map ? baselines::GpdmConditioning::kMap : baselines::GpdmConditioning::kNearest;
    return {[gpdm, mode](const Frames& observed, Index n_future) {
              return train::gpdm_predict_frames(*gpdm, observed, n_future, mode);
            },
            std::string(map ? "gpdm" : "gpdm nearest-frame") + " (" + std::string(name) + ")",
            "gpdm",
            {map ? "GPDM: the observed frames get MAP latent points with the model fixed "
                   "(docs/spec/baselines.md 2.10 mode A); --gpdm-conditioning nearest uses the "
                   "nearest training frames instead"
                 : "GPDM: the observed frames get the latent points of their nearest training "
                   "frames (docs/spec/baselines.md 2.10 mode B)"},
            false,
            {},
            actions_of_sequences(gpdm->sequence_names)};
  }
  if (kind_of_file == std::optional<std::string>("crbm")) {
    // Stochastic: each call's stream is keyed by its observed frames, so a window gets the
    // same samples whatever order, protocol or MPI rank evaluates it.
    auto crbm = std::make_shared<train::CrbmFile>(train::load_crbm(std::string(name)));
    const std::uint64_t seed = options.seed;
    return {[crbm, seed](const Frames& observed, Index n_future) {
              Rng rng = Rng(seed).split("sample").split(std::to_string(fnv1a(observed)));
              return data::unnormalize(
                  crbm->model->generate(data::normalize(observed, crbm->norm), n_future, rng),
                  crbm->norm);
            },
            "crbm (" + std::string(name) + ")",
            "crbm",
            {},
            true,
            {},
            trained_actions(crbm->provenance, std::string(name))};
  }
  if (kind_of_file == std::optional<std::string>("mlp")) {
    auto mlp = std::make_shared<train::MlpFile>(train::load_mlp(std::string(name)));
    const std::size_t n = mlp->models.size();
    std::vector<std::string> notes;
    if (n > 1) {
      notes.push_back("mlp (" + std::string(name) + "): an ensemble of " + std::to_string(n) +
                      " models; each pass of " + std::to_string(mlp->model().config().predicted) +
                      " frames is their mean, fed back to all of them");
    }
    if (mlp->model().config().space == models::MlpSpace::kPositions) {
      notes.push_back("mlp (" + std::string(name) +
                      "): predicts 3-D positions; its Euler-angle errors are those of their "
                      "least-twist joint angles (inverse kinematics), which also count the twist "
                      "about each bone that positions cannot show");
    }
    return {[mlp, members = mlp->members()](const Frames& observed, Index n_future) {
              return train::mlp_predict(members, mlp->norm, observed, n_future);
            },
            "mlp (" + std::string(name) + ")",
            "",
            std::move(notes),
            false,
            {},
            trained_actions(mlp->provenance, std::string(name))};
  }
  if (name.ends_with(".safetensors")) {
    auto loaded = std::make_shared<train::LoadedModel>(train::load_model(std::string(name)));
    const double temperature =
        loaded->model->config().output == models::OutputKind::kGmm ? options.gmm_temperature : 0.0;
    const double variance = options.gmm_variance_temperature, noise = options.feedback_noise;
    eval::Predictor inner =
        model_predictor(*loaded->model, loaded->norm, temperature, options.seed, variance, noise);
    eval::BatchPredictor inner_batch = model_batch_predictor(
        *loaded->model, loaded->norm, temperature, options.seed, variance, noise);
    // Published ERD and LSTM-3LR numbers are of the reference's Euclidean models, filed under
    // the names eval/published.cpp gives them ("lstm-3lr", as the literature writes it).
    const std::string kind = loaded->model->config().name;
    const std::string published = kind == "erd" ? "erd" : kind == "lstm3lr" ? "lstm-3lr" : "";
    return {[loaded, inner](const Frames& observed, Index n_future) {
              return inner(observed, n_future);
            },
            kind + " (" + std::string(name) + ")" +
                (temperature > 0.0 ? " sampled at temperature " + io::format_shortest(temperature) +
                                         (variance >= 0.0 && variance != temperature
                                              ? " (variances " + io::format_shortest(variance) + ")"
                                              : "")
                                   : "") +
                (noise > 0.0 ? " with feedback noise " + io::format_shortest(noise) : ""),
            published,
            {},
            temperature > 0.0 || noise > 0.0,
            [loaded, inner_batch](std::span<const Frames> observed, Index n_future) {
              return inner_batch(observed, n_future);
            },
            trained_actions(loaded->provenance, std::string(name)),
            true};
  }
  throw Error(ErrorKind::kInvalidArgument, "unknown model \"" + std::string(name) + "\"");
}

Frames as_expmap(const Frames& predicted) {
  if (predicted.cols() != kinematics::kPositionDims) return predicted;
  return kinematics::expmap_from_positions(predicted);
}

}  // namespace erd::zoo
