#include "erd/baselines/crbm.h"

#include <cmath>

#include <gtest/gtest.h>

namespace erd::baselines {
namespace {

double sig(double x) { return 1.0 / (1.0 + std::exp(-x)); }

CrbmConfig tiny() {
  CrbmConfig c;
  c.hidden = 2;
  c.order = 2;
  return c;
}

TEST(Crbm, ConditionalsMatchTheEquationsComputedDirectly) {
  Rng init(1);
  Crbm m(3, tiny(), init);
  const std::vector<float> v = {0.3f, -0.2f, 0.9f};
  const std::vector<float> hist = {0.1f, 0.2f, 0.3f, -0.4f, 0.5f, -0.6f};  // v_{t-1}, v_{t-2}
  std::vector<float> bh(3), ch(2), p(2);
  m.dynamic_biases(hist.data(), bh.data(), ch.data());
  m.hidden_probabilities(v.data(), ch.data(), p.data());
  const Index D = 3, nD = 6;
  for (Index i = 0; i < D; ++i) {
    double e = m.b()[i];
    for (Index k = 0; k < nD; ++k) e += m.A()[i * nD + k] * hist[k];
    EXPECT_NEAR(bh[i], e, 1e-6);
  }
  for (Index j = 0; j < 2; ++j) {
    double e = m.c()[j];
    for (Index k = 0; k < nD; ++k) e += m.B()[j * nD + k] * hist[k];
    EXPECT_NEAR(ch[j], e, 1e-6);
    double a = ch[j];
    for (Index i = 0; i < D; ++i) a += m.W()[j * D + i] * v[i];
    EXPECT_NEAR(p[j], sig(a), 1e-6);
  }
}

TEST(Crbm, Cd1UpdateMatchesTheReferenceRuleComputedSlowly) {
  // One sequence of n + 1 = 3 frames: exactly one training case, so the batch is that case.
  Rng init(2);
  Crbm m(3, tiny(), init);
  const Frames seq(3, 3,
                   std::vector<float>{0.5f, -0.1f, 0.2f, 0.3f, 0.4f, -0.7f, -0.2f, 0.8f, 0.1f});
  Rng shuffle(3);
  m.set_training_data({seq}, shuffle);
  ASSERT_EQ(m.cases(), 1);
  const auto W0 = m.W(), A0 = m.A(), B0 = m.B(), b0 = m.b(), c0 = m.c();
  // The slow version, drawing the same uniforms in the same order.
  Rng draws(4);
  const Index D = 3, H = 2, nD = 6;
  const float* v = &seq.values()[6];
  std::vector<double> hist = {seq(1, 0), seq(1, 1), seq(1, 2), seq(0, 0), seq(0, 1), seq(0, 2)};
  std::vector<double> bh(D), ch(H), hp(H), hs(H), vn(D), pn(H);
  for (Index i = 0; i < D; ++i) {
    bh[i] = b0[i];
    for (Index k = 0; k < nD; ++k) bh[i] += A0[i * nD + k] * hist[k];
  }
  for (Index j = 0; j < H; ++j) {
    ch[j] = c0[j];
    for (Index k = 0; k < nD; ++k) ch[j] += B0[j * nD + k] * hist[k];
    double a = ch[j];
    for (Index i = 0; i < D; ++i) a += W0[j * D + i] * v[i];
    hp[j] = sig(a);
    hs[j] = draws.uniform() < hp[j] ? 1.0 : 0.0;  // sampled positive hiddens
  }
  for (Index i = 0; i < D; ++i) {
    vn[i] = bh[i];
    for (Index j = 0; j < H; ++j) vn[i] += W0[j * D + i] * hs[j];  // mean negative visibles
  }
  for (Index j = 0; j < H; ++j) {
    double a = ch[j];
    for (Index i = 0; i < D; ++i) a += W0[j * D + i] * vn[i];
    pn[j] = sig(a);  // probability negative hiddens
  }
  Rng sample(4);
  m.train_epoch(1, sample);  // epoch 1: no momentum, so the step is eps (G - decay p)
  // Parameters are float: 2e-7 is about one float ulp at 1, where the hidden biases sit.
  const double eps = 1e-3, wd = 2e-4;
  for (Index j = 0; j < H; ++j) {
    for (Index i = 0; i < D; ++i) {
      const double g = hs[j] * v[i] - pn[j] * vn[i];
      EXPECT_NEAR(m.W()[j * D + i], W0[j * D + i] + eps * (g - wd * W0[j * D + i]), 2e-7);
    }
    for (Index k = 0; k < nD; ++k) {
      const double g = (hs[j] - pn[j]) * hist[k];
      EXPECT_NEAR(m.B()[j * nD + k], B0[j * nD + k] + eps * (g - wd * B0[j * nD + k]), 2e-7);
    }
    EXPECT_NEAR(m.c()[j], c0[j] + eps * (hs[j] - pn[j]), 2e-7);  // no decay on biases
  }
  for (Index i = 0; i < D; ++i) {
    for (Index k = 0; k < nD; ++k) {
      const double g = (v[i] - vn[i]) * hist[k];
      EXPECT_NEAR(m.A()[i * nD + k], A0[i * nD + k] + eps * (g - wd * A0[i * nD + k]), 2e-7);
    }
    EXPECT_NEAR(m.b()[i], b0[i] + eps * (v[i] - vn[i]), 2e-7);
  }
}

std::vector<Frames> sines(Index count, Index length, Index D) {
  std::vector<Frames> out;
  for (Index s = 0; s < count; ++s) {
    Frames f(length, D);
    for (Index t = 0; t < length; ++t) {
      for (Index d = 0; d < D; ++d) f(t, d) = std::sin(0.3f * t + 0.5f * s + 1.1f * d);
    }
    out.push_back(f);
  }
  return out;
}

TEST(Crbm, TrainingLowersTheReconstructionErrorAndGenerationIsSeeded) {
  CrbmConfig c;
  c.hidden = 20;
  c.learning_rate = 1e-2;
  Rng init(5), shuffle(6), sample(7);
  Crbm m(4, c, init);
  m.set_training_data(sines(6, 80, 4), shuffle);
  const double first = m.train_epoch(1, sample);
  double last = first;
  for (Index e = 2; e <= 60; ++e) last = m.train_epoch(e, sample);
  EXPECT_LT(last, 0.3 * first) << first << " -> " << last;
  const Frames prefix = sines(1, 10, 4)[0];
  Rng a(1), b(1);
  const Frames g = m.generate(prefix, 20, a);
  EXPECT_EQ(g, m.generate(prefix, 20, b));
  for (float x : g.values()) EXPECT_TRUE(std::isfinite(x));
  EXPECT_THROW(m.generate(prefix.slice_rows(0, 2), 5, a), Error);
}

}  // namespace
}  // namespace erd::baselines
