// The MLP trainer's step: one pass per window, and the rollout that feeds a pass its own
// predictions (train/mlp_training.h), checked against the model driven by hand; and the
// training state a checkpoint keeps.
#include <cmath>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/nn/optim.h"
#include "erd/train/mlp_training.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

constexpr Index kDims = 3, kObserved = 6, kPredicted = 3;

models::MotionMlpConfig tiny() {
  models::MotionMlpConfig c;
  c.dims = kDims;
  c.observed = kObserved;
  c.predicted = kPredicted;
  c.blocks = 2;
  return c;
}

// Non-trivial weights: the near-zero siMLPe init would predict the last frame and hide
// whether the second pass saw the first one's prediction.
std::unique_ptr<models::MotionMlp> random_model() {
  auto m = std::make_unique<models::MotionMlp>(tiny());
  Rng rng(7);
  for (float& p : m->params().params()) p = static_cast<float>(rng.uniform(-0.4, 0.4));
  return m;
}

Frames smooth_stream(Index frames) {
  Frames s(frames, kDims);
  for (Index t = 0; t < frames; ++t)
    for (Index d = 0; d < kDims; ++d) s(t, d) = std::sin(0.3f * static_cast<float>(t) + d);
  return s;
}

MlpTrainConfig one_window_config(Index rollout) {
  MlpTrainConfig c;
  c.batch = 1;
  c.iterations = 1;
  c.reverse = false;
  c.rollout = rollout;
  return c;
}

// rows [first, first + n) of a [frames, D] stream as a [n, 1, D] batch of one window.
std::vector<float> rows_of(const Frames& s, Index first, Index n) {
  return {s.values().begin() + first * kDims, s.values().begin() + (first + n) * kDims};
}

TEST(MlpTrainer, OnePassIsTheModelsLossOnTheWindow) {
  const Frames stream = smooth_stream(kObserved + kPredicted);  // exactly one window
  auto reference = random_model();
  reference->params().zero_grads();
  reference->forward(rows_of(stream, 0, kObserved).data(), 1);
  const double want = reference->loss(rows_of(stream, kObserved, kPredicted).data());
  reference->backward();

  auto model = random_model();
  MlpTrainer trainer(*model, std::vector<Frames>{stream}, one_window_config(1));
  const MlpStepReport r = trainer.step();
  EXPECT_NEAR(r.loss, want, 1e-9 * std::abs(want));
  EXPECT_NEAR(r.grad_norm, nn::global_norm(reference->params().grads()), 1e-6 * r.grad_norm);
}

TEST(MlpTrainer, RolloutFeedsThePassesTheirOwnPredictionsAndAveragesThem) {
  const Index span = kObserved + 2 * kPredicted;
  const Frames stream = smooth_stream(span);  // exactly one rollout window
  // By hand: pass 1 on the observed frames, pass 2 on the last `observed` frames of the
  // observed frames followed by pass 1's prediction, gradients summed then halved.
  auto reference = random_model();
  reference->params().zero_grads();
  std::vector<float> seq = rows_of(stream, 0, kObserved);
  const float* pred = reference->forward(seq.data(), 1);
  const double first = reference->loss(rows_of(stream, kObserved, kPredicted).data());
  reference->backward();
  seq.insert(seq.end(), pred, pred + kPredicted * kDims);
  reference->forward(seq.data() + kPredicted * kDims, 1);
  const double second = reference->loss(rows_of(stream, kObserved + kPredicted, kPredicted).data());
  reference->backward();
  for (float& g : reference->params().grads()) g *= 0.5f;
  ASSERT_GT(std::abs(first - second), 1e-3) << "the two passes should score differently";

  auto model = random_model();
  MlpTrainer trainer(*model, std::vector<Frames>{stream}, one_window_config(2));
  EXPECT_EQ(trainer.windows(), 1);
  const MlpStepReport r = trainer.step();
  EXPECT_NEAR(r.loss, 0.5 * (first + second), 1e-9 * r.loss);
  EXPECT_NEAR(r.grad_norm, nn::global_norm(reference->params().grads()), 1e-6 * r.grad_norm);
}

TEST(MlpTrainer, RolloutNeedsLongerWindows) {
  auto model = random_model();
  // One window of one pass, none of two.
  const std::vector<Frames> streams{smooth_stream(kObserved + kPredicted)};
  for (Index rollout : {0, 1, 2}) {
    const MlpTrainConfig config = one_window_config(rollout);
    if (rollout == 1) {
      EXPECT_EQ(MlpTrainer(*model, streams, config).windows(), 1);
    } else {
      EXPECT_THROW(MlpTrainer(*model, streams, config), Error) << "rollout " << rollout;
    }
  }
}

TEST(MlpTrainer, CheckpointKeepsTheRolloutAndTheStartingFile) {
  erd::testing::TempDir tmp;
  auto model = random_model();
  MlpTrainConfig config = one_window_config(3);
  config.init = "models/mlp.safetensors";
  MlpTrainer trainer(*model, std::vector<Frames>{smooth_stream(kObserved + 3 * kPredicted)},
                     config);
  trainer.step();
  data::NormStats norm;
  norm.mean = std::vector<double>(6 + kDims, 0.0);
  norm.std = std::vector<double>(norm.mean.size(), 1.0);
  for (Index d = 0; d < kDims; ++d) norm.used.push_back(6 + d);
  const auto path = tmp.path() / "checkpoint.safetensors";
  save_mlp(path, *model, norm, {&trainer, ""});
  const MlpFile f = load_mlp(path);
  ASSERT_TRUE(f.train_config.has_value());
  EXPECT_EQ(f.train_config->rollout, 3);
  EXPECT_EQ(f.train_config->init, "models/mlp.safetensors");
  EXPECT_EQ(f.iteration, 1);
}

}  // namespace
}  // namespace erd::train
