// File: zoo/predictors.h
//
// Maps `--model NAME` to an eval::Predictor. Each entry adapts a library model or baseline;
// the evaluation code never sees the concrete type.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/normalization.h"
#include "erd/eval/predictor.h"
#include "erd/models/erd.h"

namespace erd::zoo {

struct PredictorOptions {
  std::string ngram_train = "paper";  // "paper": walking, eating, smoking; "all": 15 actions
  Index ngram_window = 6;
  // Seed of stochastic models (the CRBM's hidden samples).
  std::uint64_t seed = 1;
  // Training files identical to a subject-5 test file are left out unless this is set.
  bool keep_test_duplicates = false;
  // How a GPDM places the observed frames in its latent space (docs/spec/baselines.md 2.10):
  // "map" (MAP latents with the model fixed, the default) or "nearest" (nearest training frame).
  std::string gpdm_conditioning = "map";
  // GMM networks: 0 decodes the most probable component's mean (the paper's reported
  // setting); > 0 samples at this temperature (nn::gmm_sample), from Rng(seed).
  double gmm_temperature = 0.0;
  // The variance's own temperature (nn::GmmTemperature); negative: the same as gmm_temperature.
  double gmm_variance_temperature = -1.0;
  // ERD-family networks: the std of the Gaussian noise added to each frame fed back
  // (models::ErdModel::generate), from Rng(seed); 0: none.
  double feedback_noise = 0.0;
};

std::vector<std::string> predictor_names();  // zero-velocity, constant-velocity, 6-gram
// "all" -> every baseline; otherwise a comma-separated list of baseline names and paths of
// model files (*.safetensors), each checked.
std::vector<std::string> parse_models(std::string_view list);

struct MadePredictor {
  eval::Predictor predict;
  std::string label;               // how results name it
  std::string published_as;        // the name of its published numbers (eval/published.h), or empty
  std::vector<std::string> notes;  // what a reader of the results must know (data excluded, ...)
  bool stochastic = false;         // its predictions depend on PredictorOptions::seed
  eval::BatchPredictor predict_batch = {};  // networks: many windows at once (or empty)
  // The actions it was trained on, where the file records them and they are not all 15
  // (empty otherwise): erd eval notes the evaluated actions it never saw.
  std::vector<std::string> trained_on = {};
  // An ERD-family network: it feeds its own frames back, so PredictorOptions::feedback_noise
  // applies to it (to nothing else).
  bool feeds_back = false;
};
// The actions of a model file's erd.provenance ("actions"), empty when it records none or
// all 15; `source` names the file in errors.
std::vector<std::string> trained_actions(const std::string& provenance, const std::string& source);
// The actions of a GPDM's training sequences ("S1/walking_1 (even) [16, 116)", ...), in first
// appearance order; empty when they are all 15.
std::vector<std::string> actions_of_sequences(const std::vector<std::string>& names);
// The note erd eval adds when `evaluated` holds actions outside made.trained_on, or nullopt.
std::optional<std::string> unseen_actions_note(const MadePredictor& made,
                                               const std::vector<std::string>& evaluated);
// A trained network as a predictor: normalise the observed frames, generate, un-normalise
// (ignored dims come back as the training mean). The model must outlive the predictor.
// temperature > 0 samples a GMM network's output (PredictorOptions::gmm_temperature) from
// Rng(seed).split("sample"), one stream per window of a batch.
// variance_temperature >= 0 gives the variances their own (nn::GmmTemperature);
// feedback_noise > 0 adds noise to every frame fed back (PredictorOptions::feedback_noise).
eval::Predictor model_predictor(models::ErdModel& model, const data::NormStats& norm,
                                double temperature = 0.0, std::uint64_t seed = 1,
                                double variance_temperature = -1.0, double feedback_noise = 0.0);
eval::BatchPredictor model_batch_predictor(models::ErdModel& model, const data::NormStats& norm,
                                           double temperature = 0.0, std::uint64_t seed = 1,
                                           double variance_temperature = -1.0,
                                           double feedback_noise = 0.0);

// dataset: the Human3.6M files the 6-gram searches; nullptr where there are none (a store),
// and then asking for the 6-gram is kInvalidArgument.
MadePredictor make_predictor(std::string_view name, const data::H36mDataset* dataset,
                             const PredictorOptions& options, ProgressSink& progress);

// A prediction as exp-map frames [n, 99], for what writes or draws joint angles (BVH, CSV,
// renders): a position model's [n, 96] positions through least-twist inverse kinematics
// (kinematics/inverse_kinematics.h; the root's rotation and translation zero, as the model
// sees them), anything else as it is.
Frames as_expmap(const Frames& predicted);

}  // namespace erd::zoo
