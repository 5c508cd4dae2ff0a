#include "erd/cli/cmd_predict.h"

#include <iostream>

#include "erd/data/expmap_writer.h"
#include "erd/eval/euler_error.h"
#include "erd/eval/protocol.h"
#include "erd/io/atomic_file.h"
#include "erd/io/bvh_h36m.h"
#include "erd/io/safetensors.h"
#include "erd/train/checkpoint.h"
#include "erd/zoo/predictors.h"

namespace erd::cli {

void add_model_flags(CLI::App& cmd, std::string& model, bool& sample, unsigned long long& seed,
                     double& temperature, double& variance_temperature, double& feedback_noise) {
  cmd.add_option("--model", model, "Trained model file (.safetensors)")->required();
  cmd.add_flag("--sample", sample,
               "GMM models: sample the mixture instead of taking the most probable mean");
  cmd.add_option("--seed", seed, "Seed of --sample")->capture_default_str();
  cmd.add_option("--temperature", temperature,
                 "Temperature of --sample: mixture logits / T, variances x T (sketch-rnn's; "
                 "1: the model's own distribution)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd.add_option("--variance-temperature", variance_temperature,
                 "The variances' own temperature of --sample (default: --temperature's); 0 takes "
                 "the drawn component's mean, so the motion switches modes without per-frame noise")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--feedback-noise", feedback_noise,
                 "ERD, ERD-GMM, LSTM-3LR: the std of Gaussian noise added to each frame fed back "
                 "as the next input (in the training's normalised units, as its noise "
                 "curriculum), not to the frames written; drawn from --seed")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
}

nn::GmmTemperature gmm_temperature(double temperature, double variance_temperature) {
  return {temperature, variance_temperature >= 0.0 ? variance_temperature : temperature};
}

CLI::App* add_predict(CLI::App& app, PredictFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "predict", "Continue a motion prefix with a trained model; write exp-map text");
  add_model_flags(*cmd, f.model, f.sample, f.seed, f.temperature, f.variance_temperature,
                  f.feedback_noise);
  add_prefix_flags(*cmd, f.prefix);
  cmd->add_option("--frames", f.frames, "Frames to predict (25 fps)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", f.out, "Output file, or - for stdout")->capture_default_str();
  return cmd;
}

Frames continue_and_write(const std::string& model, const Prefix& prefix, Index frames, bool sample,
                          unsigned long long seed, const std::string& out, const DataFlags& data,
                          nn::GmmTemperature temperature, double feedback_noise) {
  const std::optional<std::string> kind = model.ends_with(".safetensors")
                                              ? io::read_safetensors(model).meta("erd.model")
                                              : std::nullopt;
  Frames future;
  if (model.ends_with(".safetensors") && kind != std::optional<std::string>("crbm") &&
      kind != std::optional<std::string>("gpdm") && kind != std::optional<std::string>("mlp")) {
    // A network: --sample draws from a GMM output instead of taking its most probable mean.
    train::LoadedModel loaded = train::load_model(model);
    Rng rng = Rng(seed).split("sample");
    future = data::unnormalize(
        loaded.model->generate(
            data::normalize(prefix.observed, loaded.norm), frames,
            sample ? models::GmmDecode::kSample : models::GmmDecode::kMostProbableMean, &rng,
            temperature, feedback_noise),
        loaded.norm);
  } else {
    // Only the 6-gram searches the Human3.6M files.
    ERD_CHECK(feedback_noise == 0.0, ErrorKind::kInvalidArgument,
              "--feedback-noise: only the ERD family feeds its own frames back, not ", model);
    std::optional<data::H36mDataset> dataset;
    if (model == "6-gram") dataset.emplace(data::resolve_data_dir(data.data));
    zoo::PredictorOptions options;
    options.seed = seed;
    NullProgress quiet;
    future =
        zoo::as_expmap(zoo::make_predictor(model, dataset ? &*dataset : nullptr, options, quiet)
                           .predict(prefix.observed, frames));
  }
  // A .bvh name gets BVH: of the input's skeleton for a BVH input (at the model's rate, each
  // root increment one step); otherwise of Human3.6M (25 fps, the root trajectory from the
  // predicted increments, each standing for two raw 50 fps steps).
  std::string text;
  if (!out.ends_with(".bvh")) {
    text = data::format_expmap_text(future);
  } else if (prefix.skeleton) {
    text =
        io::format_bvh(io::motion_to_bvh(*prefix.skeleton, future, {prefix.fps, true, 1.0, 1.0}));
  } else {
    text = io::format_bvh(io::h36m_to_bvh(future, {25.0, true, 1.0, 2.0}));
  }
  if (out == "-") {
    std::cout << text;
  } else {
    io::write_file_atomic(out, text);
  }
  return future;
}

int run_predict(const PredictFlags& f, bool quiet) {
  const Prefix prefix = load_prefix(f.prefix, f.frames, model_fps(f.model));
  const Frames future =
      continue_and_write(f.model, prefix, f.frames, f.sample, f.seed, f.out, f.prefix.data,
                         gmm_temperature(f.temperature, f.variance_temperature), f.feedback_noise);
  if (!quiet) {
    std::cerr << "predict: " << f.frames << " frames after " << prefix.description << "\n";
    if (prefix.truth && prefix.truth->rows() == f.frames) {
      const auto e = eval::euler_frame_errors(*prefix.truth, future);
      std::cerr << "Euler-angle error against the ground truth:";  // 25 fps horizons
      for (int ms : eval::kStandardHorizonsMs) {
        if (eval::horizon_frame(ms) < f.frames)
          std::cerr << " " << ms << " ms " << e[eval::horizon_frame(ms)];
      }
      std::cerr << "\n";
    }
  }
  return 0;
}

}  // namespace erd::cli
