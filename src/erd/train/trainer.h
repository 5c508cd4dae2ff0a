// File: train/trainer.h
//
// The training loop of the ERD and LSTM-3LR (docs/spec/protocol.md 7.5): mini-batches of shuffled
// windows, the denoising curriculum on the inputs, next-frame loss, BPTT, global-norm
// clipping, SGD with momentum (or Adam) under a step learning-rate schedule. As in the
// reference, the learning rate and the noise level are read from their schedules once per
// epoch, at its start.
//
// A Trainer is fully described by its TrainState plus the parameters and optimiser
// buffers, which is what a checkpoint stores; resuming from one continues exactly as an
// uninterrupted run would (same seed, same thread count).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/streams.h"
#include "erd/models/erd.h"
#include "erd/nn/optim.h"
#include "erd/train/windows.h"

namespace erd::train {

struct TrainConfig {
  WindowSpec windows;
  Index batch = 100;
  long long iterations = 15000;
  std::string optimizer = "sgd";  // "sgd" (momentum, the reference) or "adam"
  double momentum = 0.99;
  nn::StepSchedule lr{1e-3, {{1500, 0.1}, {4500, 0.1}}};
  double clip = 25.0;
  // (iteration from which it applies, noise std); the reference's curriculum.
  std::vector<std::pair<long long, double>> noise = {{0, 1e-5},   {250, 0.01}, {500, 0.05},
                                                     {1000, 0.1}, {1300, 0.2}, {2000, 0.3},
                                                     {2500, 0.5}, {3300, 0.7}};
  // Std of the posture jitter in normalised units (train/windows.h); 0, the reference: none.
  double posture_jitter = 0.0;
  // Auto-conditioning (Zhou, Li et al., ICLR 2018; train/windows.h auto_condition_flags):
  // from each window's first step, ac_ground_truth steps fed the data alternate with
  // ac_condition steps fed the network's own previous output. ac_condition 0, the
  // reference: every input from the data.
  Index ac_ground_truth = 0, ac_condition = 0;
  std::uint64_t seed = 1;
  // The model file a fine-tune started from (erd train --init; its parameters at iteration
  // 0, a fresh optimiser); empty for a random initialisation.
  std::string init;
};

double noise_at(const TrainConfig& config, long long iteration);

struct TrainState {
  long long iteration = 0;  // steps done
  Index epoch = 0;
  Index position = 0;     // windows of this epoch already used
  double epoch_lr = 0.0;  // schedules read at the start of the epoch
  double epoch_noise = 0.0;
};

struct StepReport {
  long long iteration;
  double loss;
  double grad_norm;  // before clipping
  double lr;
  double noise;
};

class Trainer {
 public:
  // streams: [n, input_dims] normalised frames, in memory or read from a store.
  Trainer(models::ErdModel& model, std::shared_ptr<const data::Streams> streams,
          TrainConfig config);
  Trainer(models::ErdModel& model, std::vector<Frames> streams, TrainConfig config)
      : Trainer(model, std::make_shared<const data::MemoryStreams>(std::move(streams)),
                std::move(config)) {}

  StepReport step();
  bool done() const { return state_.iteration >= config_.iterations; }

  const TrainConfig& config() const { return config_; }
  const TrainState& state() const { return state_; }
  Index windows() const { return static_cast<Index>(windows_.size()); }
  // The optimiser buffers, for checkpoints (velocity for SGD; m, v for Adam).
  nn::SgdMomentum& sgd() { return sgd_; }
  nn::Adam& adam() { return adam_; }
  const nn::SgdMomentum& sgd() const { return sgd_; }
  const nn::Adam& adam() const { return adam_; }
  void restore(const TrainState& state);

 private:
  void start_epoch();

  models::ErdModel& model_;
  std::shared_ptr<const data::Streams> streams_;
  TrainConfig config_;
  std::vector<Window> windows_;
  std::vector<Index> order_;
  TrainState state_;
  nn::SgdMomentum sgd_;
  nn::Adam adam_;
  FloatBuffer x_, y_;
  std::vector<char> feedback_;  // per step of a window; empty without auto-conditioning
};

}  // namespace erd::train
