#include "erd/train/trainer.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/nn/precision.h"
#include "erd/train/data_parallel.h"

namespace erd::train {

double noise_at(const TrainConfig& config, long long iteration) {
  double std = 0.0;
  for (const auto& [from, value] : config.noise) {
    if (iteration >= from) std = value;
  }
  return std;
}

Trainer::Trainer(models::ErdModel& model, std::shared_ptr<const data::Streams> streams,
                 TrainConfig config)
    : model_(model), streams_(std::move(streams)), config_(std::move(config)) {
  ERD_CHECK(streams_->count() > 0, ErrorKind::kInvalidArgument, "train: no training sequences");
  ERD_CHECK(streams_->dims() == model_.config().input_dims, ErrorKind::kShape,
            "train: frames have ", streams_->dims(), " dims, the model expects ",
            model_.config().input_dims);
  ERD_CHECK(config_.batch >= 1, ErrorKind::kInvalidArgument, "train: batch must be >= 1");
  ERD_CHECK(config_.optimizer == "sgd" || config_.optimizer == "adam", ErrorKind::kInvalidArgument,
            "train: optimizer must be sgd or adam, got ", config_.optimizer);
  windows_ = make_windows(*streams_, config_.windows);
  ERD_CHECK(!windows_.empty(), ErrorKind::kInvalidArgument,
            "train: no sequence is longer than a window of ",
            config_.windows.length + config_.windows.first + 1, " frames");
  ERD_CHECK(config_.ac_condition == 0 || config_.ac_ground_truth >= 1, ErrorKind::kInvalidArgument,
            "train: auto-conditioning needs at least one ground-truth step per cycle");
  if (config_.ac_condition > 0) {
    feedback_ =
        auto_condition_flags(config_.windows.length, config_.ac_ground_truth, config_.ac_condition);
  }
  sgd_.momentum = config_.momentum;
  start_epoch();
}

void Trainer::start_epoch() {
  order_ = epoch_order(static_cast<Index>(windows_.size()), config_.seed, state_.epoch);
  state_.epoch_lr = config_.lr.at(state_.iteration);
  state_.epoch_noise = noise_at(config_, state_.iteration);
}

void Trainer::restore(const TrainState& state) {
  state_ = state;
  order_ = epoch_order(static_cast<Index>(windows_.size()), config_.seed, state_.epoch);
}

StepReport Trainer::step() {
  if (state_.position >= static_cast<Index>(order_.size())) {
    ++state_.epoch;
    state_.position = 0;
    start_epoch();
  }
  const Index B =
      std::min<Index>(config_.batch, static_cast<Index>(order_.size()) - state_.position);
  const Index L = config_.windows.length;
  const Index D = model_.config().input_dims;
  // This process's share of the global batch (all of it without MPI, train/data_parallel.h).
  const Shard shard = shard_of(B);
  auto& ps = model_.params();
  ps.zero_grads();
  double local_loss = 0.0;
  if (shard.count > 0) {
    // One BF16 copy of the weights for forward and backward (a no-op under F32).
    const nn::Bf16Weights bf16(ps.params());
    x_.resize(static_cast<std::size_t>(L * shard.count * D));
    y_.resize(static_cast<std::size_t>(L * shard.count * D));
    fill_batch(*streams_, windows_, order_, state_.position + shard.begin, shard.count,
               config_.windows, state_.epoch_noise, config_.posture_jitter, config_.seed,
               state_.epoch, x_.data(), y_.data());
    if (feedback_.empty()) {
      model_.forward(x_.data(), L, shard.count);
    } else {
      model_.forward_fed_back(x_.data(), feedback_, L, shard.count);
    }
    local_loss = model_.loss(y_.data());
    model_.backward();
  }
  const double loss = reduce_step(ps.grads(), local_loss, shard.count, B);
  const double norm = nn::clip_global_norm(ps.grads(), config_.clip);
  // A numerical failure stops the run before it touches the parameters, so the last
  // checkpoint stays good.
  ERD_CHECK(std::isfinite(loss) && std::isfinite(norm), ErrorKind::kNumeric, "iteration ",
            state_.iteration + 1, ": ", std::isfinite(loss) ? "gradient norm" : "loss",
            " is not finite (loss ", loss, ", gradient norm ", norm, ")");
  if (config_.optimizer == "sgd") {
    sgd_.step(ps.params(), ps.grads(), state_.epoch_lr);
  } else {
    adam_.step(ps.params(), ps.grads(), state_.epoch_lr);
  }
  state_.position += B;
  ++state_.iteration;
  return {state_.iteration, loss, norm, state_.epoch_lr, state_.epoch_noise};
}

}  // namespace erd::train
