// File: cli/cmd_predict.h
//
// `erd predict`: continues a prefix with a trained model for --frames frames (25 fps)
// and writes them as exp-map text, the layout of the input. For a test window it also
// prints the Euler-angle error against the ground truth at the standard horizons.
#pragma once

#include <CLI/CLI.hpp>

#include "erd/cli/prefix.h"
#include "erd/nn/loss.h"

namespace erd::cli {

struct PredictFlags {
  PrefixFlags prefix;
  std::string model;
  long long frames = 100;
  std::string out = "-";
  bool sample = false;
  unsigned long long seed = 1;
  double temperature = 1.0;
  double variance_temperature = -1.0;  // < 0: the same as temperature
  double feedback_noise = 0.0;         // ERD family: std of the noise on each frame fed back
};

CLI::App* add_predict(CLI::App& app, PredictFlags& flags);
int run_predict(const PredictFlags& flags, bool quiet);

// --temperature and --variance-temperature (< 0: the same) as one nn::GmmTemperature.
nn::GmmTemperature gmm_temperature(double temperature, double variance_temperature);
// Shared with `erd generate`: --model, --sample, --seed, --temperature, --variance-temperature,
// --feedback-noise.
void add_model_flags(CLI::App& cmd, std::string& model, bool& sample, unsigned long long& seed,
                     double& temperature, double& variance_temperature, double& feedback_noise);
// Loads the model (a network checkpoint, a CRBM or GPDM file, or a baseline name),
// continues the prefix for `frames` frames (raw 99 dims) and writes them as exp-map text to
// `out` ("-": stdout), or as BVH when `out` ends in .bvh. `data` locates the training data
// the 6-gram searches.
// temperature: of sample (nn::gmm_sample); feedback_noise: models::ErdModel::generate's.
Frames continue_and_write(const std::string& model, const Prefix& prefix, Index frames, bool sample,
                          unsigned long long seed, const std::string& out, const DataFlags& data,
                          nn::GmmTemperature temperature = {}, double feedback_noise = 0.0);

}  // namespace erd::cli
