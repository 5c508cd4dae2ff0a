#include "erd/models/erd.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "erd/nn/optim.h"

#include "tests/test_util.h"

namespace erd::models {
namespace {

ErdConfig tiny(OutputKind output) {
  ErdConfig c;
  c.name = "tiny";
  c.input_dims = 4;
  c.encoder = {{6, true}, {5, false}};
  c.lstm = {4, 3};
  c.decoder = {{5, true}, {4, true}};
  c.output = output;
  c.gmm = {2, 1e-2};
  c.init_scale = 0.5;
  return c;
}

ErdConfig tiny_lstm3lr() {
  ErdConfig c = lstm3lr_paper_config(4);
  c.lstm = {4, 3, 5};
  c.init_scale = 0.5;
  return c;
}

using erd::testing::random_floats;

TEST(ErdConfig, PaperPresetsHaveThePublishedParameterCounts) {
  // docs/spec/protocol.md 7.1-7.2, counted from the reference code.
  EXPECT_EQ(ErdModel(erd_paper_config(54)).params().size(), 17348054);
  EXPECT_EQ(ErdModel(lstm3lr_paper_config(54)).params().size(), 20831054);
}

TEST(ErdConfig, RejectsEmptyLayers) {
  ErdConfig c = tiny(OutputKind::kEuclidean);
  c.lstm = {};
  EXPECT_THROW(ErdModel{c}, Error);
  c = tiny(OutputKind::kEuclidean);
  c.encoder[0].size = 0;
  EXPECT_THROW(ErdModel{c}, Error);
}

// Whole-model check in float (docs/style.md 2): central differences with eps 1e-3 on a
// seeded sample of parameters. Float rounding of a loss of order 10 is about 1e-6, so the
// numeric gradient is good to ~1e-3; the tolerance is 2e-3 + 3e-2 |numeric|. Every
// parameter, biases included, is drawn from U(-0.5, 0.5): with the reference's zero biases
// the ReLU inputs of a tiny deep net are ~1e-3, within eps of the kink, where finite
// differences mislead.
// With `feedback` (forward_fed_back's flags, one per step) the inputs of the flagged steps
// are the network's own outputs, and the gradient through them is checked too.
void expect_model_gradients(ErdConfig config, unsigned seed, std::vector<char> feedback = {}) {
  ErdModel model(config);
  Rng rng(seed);
  for (float& p : model.params().params()) p = static_cast<float>(rng.uniform(-0.5, 0.5));
  const Index T = feedback.empty() ? 3 : static_cast<Index>(feedback.size()), B = 2,
              D = config.input_dims;
  const auto x = random_floats(T * B * D, seed + 1);
  const auto target = random_floats(T * B * D, seed + 2);
  auto run = [&] {
    if (feedback.empty()) {
      model.forward(x.data(), T, B);
    } else {
      model.forward_fed_back(x.data(), feedback, T, B);
    }
    return model.loss(target.data());
  };
  run();
  model.params().zero_grads();
  model.backward();
  const std::vector<float> analytic(model.params().grads().begin(), model.params().grads().end());
  auto params = model.params().params();
  std::mt19937 gen(seed);
  int failures = 0;
  for (int n = 0; n < 300; ++n) {
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, params.size() - 1)(gen);
    const float keep = params[i];
    auto central = [&](float eps) {
      params[i] = keep + eps;
      const double up = run();
      params[i] = keep - eps;
      const double down = run();
      params[i] = keep;
      return (up - down) / (static_cast<double>(keep + eps) - static_cast<double>(keep - eps));
    };
    auto off = [&](double numeric) {
      return std::abs(analytic[i] - numeric) > 2e-3 + 3e-2 * std::abs(numeric);
    };
    double numeric = central(1e-3f);
    // A ReLU input within eps of its kink bends the difference; a narrower one (its rounding
    // error still ~2e-3) tells a kink from a wrong gradient, which misses at both.
    if (off(numeric)) numeric = central(2.5e-4f);
    if (off(numeric) && failures++ < 5) {
      ADD_FAILURE() << config.name << " param " << i << ": analytic " << analytic[i] << ", numeric "
                    << numeric;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(ErdModel, EuclideanGradientsMatchFiniteDifferences) {
  expect_model_gradients(tiny(OutputKind::kEuclidean), 1);
}
TEST(ErdModel, GmmGradientsMatchFiniteDifferences) {
  expect_model_gradients(tiny(OutputKind::kGmm), 2);
}
TEST(ErdModel, Lstm3lrGradientsMatchFiniteDifferences) {
  expect_model_gradients(tiny_lstm3lr(), 3);
}

TEST(ErdModel, WithoutSkipsOrPeepholesGradientsStillMatch) {
  ErdConfig c = tiny(OutputKind::kEuclidean);
  c.skip_input = c.skip_output = c.peepholes = false;
  expect_model_gradients(c, 4);
}

// Auto-conditioning: steps 2-3 and 5 are fed the previous output, so the gradient of every
// later loss term reaches the earlier steps also through the fed-back frames.
const std::vector<char> kFeedback = {0, 0, 1, 1, 0, 1};
TEST(ErdModel, FedBackGradientsMatchFiniteDifferences) {
  expect_model_gradients(tiny(OutputKind::kEuclidean), 5, kFeedback);
}
TEST(ErdModel, FedBackLstm3lrGradientsMatchFiniteDifferences) {
  expect_model_gradients(tiny_lstm3lr(), 6, kFeedback);
}
TEST(ErdModel, FedBackWithoutSkipsOrPeepholesGradientsMatch) {
  ErdConfig c = tiny(OutputKind::kEuclidean);
  c.skip_input = c.skip_output = c.peepholes = false;
  expect_model_gradients(c, 7, kFeedback);
}

// With no step fed back, the step-major path computes what the layer-major one does, BPTT
// truncation included (products of B rows instead of T*B sum in another order: 1e-5).
TEST(ErdModel, FedBackWithNoFeedbackEqualsForwardAndBackward) {
  for (const ErdConfig& base : {tiny(OutputKind::kEuclidean), tiny_lstm3lr()}) {
    ErdConfig config = base;
    config.bptt_truncate = 4;
    ErdModel model(config);
    Rng rng(8);
    model.init(rng);
    const Index T = 7, B = 3, D = config.input_dims;
    const auto x = random_floats(T * B * D, 9);
    const auto target = random_floats(T * B * D, 10);
    const float* y = model.forward(x.data(), T, B);
    const std::vector<float> y_layer(y, y + T * B * D);
    const double loss_layer = model.loss(target.data());
    model.params().zero_grads();
    model.backward();
    const std::vector<float> g_layer(model.params().grads().begin(), model.params().grads().end());
    y = model.forward_fed_back(x.data(), std::vector<char>(T, 0), T, B);
    for (Index i = 0; i < T * B * D; ++i)
      ASSERT_NEAR(y[i], y_layer[i], 1e-5) << config.name << " " << i;
    EXPECT_NEAR(model.loss(target.data()), loss_layer, 1e-5 * loss_layer);
    model.params().zero_grads();
    model.backward();
    const auto g = model.params().grads();
    for (std::size_t i = 0; i < g.size(); ++i) {
      ASSERT_NEAR(g[i], g_layer[i], 1e-5 + 1e-4 * std::abs(g_layer[i])) << config.name << " " << i;
    }
  }
}

// Fed back from step 3 on, the outputs are generation's: generate() observes the first 3
// frames and feeds each prediction back.
TEST(ErdModel, FedBackOutputsAreGeneratedFrames) {
  ErdModel model(tiny(OutputKind::kEuclidean));
  Rng rng(11);
  model.init(rng);
  const Index T = 6, D = 4;
  const auto x = random_floats(T * D, 12);
  Frames prefix(3, D);
  for (Index t = 0; t < 3; ++t) {
    for (Index d = 0; d < D; ++d) prefix(t, d) = x[t * D + d];
  }
  const Frames generated = model.generate(prefix, 3);
  const float* y = model.forward_fed_back(x.data(), std::vector<char>{0, 0, 0, 1, 1, 1}, T, 1);
  for (Index f = 0; f < 3; ++f) {
    for (Index d = 0; d < D; ++d) EXPECT_NEAR(y[(2 + f) * D + d], generated(f, d), 1e-5) << f;
  }
  EXPECT_NEAR(model.inputs()[4 * D], y[3 * D], 0.0f);  // step 4 was fed step 3's output
}

TEST(ErdModel, FedBackRefusesGmmAndBadFlags) {
  ErdModel gmm(tiny(OutputKind::kGmm));
  const auto x = random_floats(3 * 4, 13);
  EXPECT_THROW(gmm.forward_fed_back(x.data(), std::vector<char>{0, 1, 1}, 3, 1), Error);
  ErdModel model(tiny(OutputKind::kEuclidean));
  EXPECT_THROW(model.forward_fed_back(x.data(), std::vector<char>{1, 0, 0}, 3, 1), Error);
  EXPECT_THROW(model.forward_fed_back(x.data(), std::vector<char>{0, 0}, 3, 1), Error);
}

TEST(ErdModel, OverfitsATinyBatch) {
  ErdConfig c = tiny(OutputKind::kEuclidean);
  c.encoder = {{16, true}, {16, false}};
  c.lstm = {16, 16};
  c.decoder = {{16, true}, {8, true}};
  c.init_scale = 0.1;
  ErdModel model(c);
  Rng rng(5);
  model.init(rng);
  const Index T = 6, B = 3, D = 4;
  // A smooth sequence to predict one step ahead.
  std::vector<float> x(T * B * D), y(T * B * D);
  for (Index t = 0; t < T; ++t) {
    for (Index b = 0; b < B; ++b) {
      for (Index d = 0; d < D; ++d) {
        x[(t * B + b) * D + d] = std::sin(0.5f * t + b + d);
        y[(t * B + b) * D + d] = std::sin(0.5f * (t + 1) + b + d);
      }
    }
  }
  nn::Adam adam;
  double first = 0, last = 0;
  for (int step = 0; step < 500; ++step) {
    model.forward(x.data(), T, B);
    last = model.loss(y.data());
    if (step == 0) first = last;
    model.params().zero_grads();
    model.backward();
    adam.step(model.params().params(), model.params().grads(), 1e-2);
  }
  EXPECT_GT(first, 5.0);
  EXPECT_LT(last, 0.05 * first);
}

TEST(ErdModel, GenerationCarryingStateEqualsRerunningTheWholeSequence) {
  // The reference re-runs the network from zero state over the growing sequence and keeps
  // the last output (docs/spec/protocol.md 7.6); carrying the state must give the same frames.
  for (const ErdConfig& c : {tiny(OutputKind::kEuclidean), tiny_lstm3lr()}) {
    ErdModel model(c);
    Rng rng(6);
    model.init(rng);
    const Index n = 5, future = 4, D = c.input_dims;
    const auto p = random_floats(n * D, 7);
    const Frames prefix(n, D, p);
    const Frames fast = model.generate(prefix, future);
    std::vector<float> seq = p;
    for (Index f = 0; f < future; ++f) {
      const Index len = n + f;
      const float* y = model.forward(seq.data(), len, 1);
      for (Index d = 0; d < D; ++d) {
        EXPECT_NEAR(fast(f, d), y[(len - 1) * D + d], 1e-5) << c.name << " frame " << f;
      }
      seq.insert(seq.end(), y + (len - 1) * D, y + len * D);
    }
  }
}

TEST(ErdModel, GmmSamplingIsSeededAndMostProbableMeanIsDeterministic) {
  ErdModel model(tiny(OutputKind::kGmm));
  Rng rng(8);
  model.init(rng);
  const Frames prefix(3, 4, random_floats(12, 9));
  EXPECT_EQ(model.generate(prefix, 5), model.generate(prefix, 5));
  Rng a(1), b(1), c(2);
  const Frames s1 = model.generate(prefix, 5, GmmDecode::kSample, &a);
  EXPECT_EQ(s1, model.generate(prefix, 5, GmmDecode::kSample, &b));
  EXPECT_NE(s1, model.generate(prefix, 5, GmmDecode::kSample, &c));
  EXPECT_THROW(model.generate(prefix, 5, GmmDecode::kSample, nullptr), Error);
}

// Feedback noise perturbs what is fed back, never what is returned: the first predicted
// frame (made from the clean prefix) is the noiseless one, the later ones differ, a seed gives
// the same motion twice, and a std of 0 is the plain generation.
TEST(ErdModel, FeedbackNoiseChangesTheInputsFedBackNotTheFirstFrame) {
  ErdModel model(tiny(OutputKind::kEuclidean));
  Rng rng(8);
  model.init(rng);
  const Frames prefix(3, 4, random_floats(12, 9));
  const Frames clean = model.generate(prefix, 6);
  Rng a(1), b(1), z(1);
  const Frames noisy = model.generate(prefix, 6, GmmDecode::kMostProbableMean, &a, {}, 0.3);
  EXPECT_EQ(noisy, model.generate(prefix, 6, GmmDecode::kMostProbableMean, &b, {}, 0.3));
  EXPECT_EQ(clean, model.generate(prefix, 6, GmmDecode::kMostProbableMean, &z, {}, 0.0));
  for (Index d = 0; d < 4; ++d) EXPECT_EQ(noisy(0, d), clean(0, d)) << d;
  double moved = 0;
  for (Index f = 1; f < 6; ++f)
    for (Index d = 0; d < 4; ++d) moved += std::abs(noisy(f, d) - clean(f, d));
  EXPECT_GT(moved, 1e-3);
  EXPECT_THROW(model.generate(prefix, 6, GmmDecode::kMostProbableMean, nullptr, {}, 0.3), Error);
  EXPECT_THROW(model.generate(prefix, 6, GmmDecode::kMostProbableMean, &a, {}, -1.0), Error);
}

TEST(ErdModel, BatchedGenerationEqualsOnePrefixAtATime) {
  // generate_batch runs B prefixes as one [T, B, D] batch; every prediction must be the one
  // generate() gives for that prefix alone (up to the order of float sums), for the
  // Euclidean, GMM (most probable mean and seeded sampling) and LSTM-3LR forms.
  for (const ErdConfig& c :
       {tiny(OutputKind::kEuclidean), tiny(OutputKind::kGmm), tiny_lstm3lr()}) {
    ErdModel model(c);
    Rng rng(10);
    model.init(rng);
    const Index n = 6, future = 7, D = c.input_dims, B = 3;
    std::vector<Frames> prefixes;
    for (Index b = 0; b < B; ++b)
      prefixes.emplace_back(n, D, random_floats(n * D, 20 + static_cast<unsigned>(b)));
    const std::vector<Frames> together = model.generate_batch(prefixes, future);
    ASSERT_EQ(together.size(), static_cast<std::size_t>(B));
    for (Index b = 0; b < B; ++b) {
      const Frames alone = model.generate(prefixes[b], future);
      for (Index f = 0; f < future; ++f)
        for (Index d = 0; d < D; ++d)
          EXPECT_NEAR(together[b](f, d), alone(f, d), 1e-5) << c.name << " prefix " << b;
    }
    if (c.output != OutputKind::kGmm) continue;
    std::vector<Rng> seeds = {Rng(1), Rng(2), Rng(3)};
    std::vector<Rng*> rngs = {&seeds[0], &seeds[1], &seeds[2]};
    const auto sampled = model.generate_batch(prefixes, future, GmmDecode::kSample, rngs);
    for (Index b = 0; b < B; ++b) {
      Rng own(static_cast<std::uint64_t>(b + 1));
      const Frames alone = model.generate(prefixes[b], future, GmmDecode::kSample, &own);
      for (Index f = 0; f < future; ++f)
        for (Index d = 0; d < D; ++d) EXPECT_NEAR(sampled[b](f, d), alone(f, d), 1e-4);
    }
    EXPECT_THROW(model.generate_batch(prefixes, future, GmmDecode::kSample), Error);
  }
  // Prefixes of one batch must have one length.
  ErdModel model(tiny(OutputKind::kEuclidean));
  const std::vector<Frames> mixed = {Frames(3, 4), Frames(4, 4)};
  EXPECT_THROW(model.generate_batch(mixed, 2), Error);
}

}  // namespace
}  // namespace erd::models
