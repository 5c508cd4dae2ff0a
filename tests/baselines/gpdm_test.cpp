#include "erd/baselines/gpdm.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "tests/nn/gradcheck.h"
#include "tests/test_util.h"

namespace erd::baselines {
namespace {

// A periodic motion: D phase-shifted sines and their harmonics, period `period` frames,
// starting at phase `phase` (frames).
Frames cycle(Index frames, Index D, double period, double phase) {
  Frames f(frames, D);
  for (Index t = 0; t < frames; ++t) {
    const double a = 2.0 * std::numbers::pi * (static_cast<double>(t) + phase) / period;
    for (Index d = 0; d < D; ++d)
      f(t, d) = static_cast<float>(std::sin(a + 0.7 * static_cast<double>(d)) +
                                   0.3 * std::cos(2.0 * a + static_cast<double>(d)));
  }
  return f;
}

// A small state away from the start values, so that every term of the gradient is exercised.
GpdmState small_state(bool second_order) {
  const std::vector<Frames> seqs = {cycle(16, 5, 11.0, 0.0), cycle(14, 5, 11.0, 3.5)};
  Gpdm g(seqs, GpdmConfig{.second_order = second_order});
  GpdmState s = g.state();
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (double& x : s.X) x += u(gen);
  s.log_theta = {0.3, 0.0, 1.4};
  s.log_alpha = {std::log(0.7), 0.4, std::log(0.3), 1.2};
  for (std::size_t d = 0; d < s.w.size(); ++d) s.w[d] = 0.8 + 0.1 * static_cast<double>(d);
  return s;
}

void check_gradient(bool second_order) {
  GpdmConfig config{.second_order = second_order};
  GpdmState s = small_state(second_order);
  GpdmGradient g;
  gpdm_objective(s, config, &g);
  auto loss = [&] { return gpdm_objective(s, config, nullptr); };
  testing::expect_gradient("dX", s.X, g.dX, loss);
  std::vector<double> lt(s.log_theta.begin(), s.log_theta.end());
  std::vector<double> dlt(g.dlog_theta.begin(), g.dlog_theta.end());
  // ln theta_2 is frozen (its gradient is forced to 0 by the reference), so only 1 and 3.
  for (std::size_t k : {0u, 2u}) {
    std::vector<double> one = {lt[k]};
    testing::expect_gradient("dlog_theta", one, {dlt[k]}, [&] {
      s.log_theta[k] = one[0];
      const double v = loss();
      s.log_theta[k] = lt[k];
      return v;
    });
  }
  EXPECT_EQ(g.dlog_theta[1], 0.0);
  std::vector<double> la(s.log_alpha.begin(), s.log_alpha.end());
  testing::expect_gradient("dlog_alpha", la,
                           std::vector<double>(g.dlog_alpha.begin(), g.dlog_alpha.end()), [&] {
                             std::copy(la.begin(), la.end(), s.log_alpha.begin());
                             return loss();
                           });
}

TEST(Gpdm, GradientMatchesCentralDifferences) { check_gradient(true); }
TEST(Gpdm, FirstOrderGradientMatchesCentralDifferences) { check_gradient(false); }

TEST(Gpdm, ObjectiveValueMatchesADirectComputation) {
  // One sequence of 4 frames, q = 1, D = 1, second order: every term written out by hand.
  GpdmState s;
  s.N = 4;
  s.D = 1;
  s.q = 1;
  s.Y = {0.5, -0.2, 0.1, -0.4};
  s.X = {0.3, -0.1, 0.4, 0.2};
  s.starts = {0};
  s.log_theta = {std::log(2.0), 0.0, std::log(10.0)};
  s.log_alpha = {std::log(0.5), std::log(3.0), std::log(0.2), std::log(20.0)};
  s.w = {1.5};
  const double l2pi = std::log(2 * std::numbers::pi);
  // K_Y 4x4 by hand-written loops, then its log-det and quadratic form through 2x2 blocks is
  // too long: use Eigen-free Gaussian elimination on the tiny matrices instead.
  auto solve_logdet = [](std::vector<double> A, std::vector<double> b, int n, double& logdet) {
    logdet = 0.0;
    for (int c = 0; c < n; ++c) {
      logdet += std::log(A[c * n + c]);
      for (int r = c + 1; r < n; ++r) {
        const double f = A[r * n + c] / A[c * n + c];
        for (int k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
        b[r] -= f * b[c];
      }
    }
    for (int r = n - 1; r >= 0; --r) {
      for (int k = r + 1; k < n; ++k) b[r] -= A[r * n + k] * b[k];
      b[r] /= A[r * n + r];
    }
    return b;
  };
  std::vector<double> K(16);
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      const double d = s.X[a] - s.X[b];
      K[a * 4 + b] = std::exp(-0.5 * 2.0 * d * d) + (a == b ? 0.1 : 0.0);
    }
  std::vector<double> yw = {0.75, -0.3, 0.15, -0.6};
  double logdet_y;
  const auto ky = solve_logdet(K, yw, 4, logdet_y);
  double quad_y = 0;
  for (int a = 0; a < 4; ++a) quad_y += yw[a] * ky[a];
  double L = 0.5 * 4 * l2pi + 0.5 * logdet_y + 0.5 * quad_y - 4 * std::log(1.5);
  L += std::log(2.0) + 0.0 + std::log(10.0);
  L += -std::log(2.0) + 0.5 * std::log(2 * std::numbers::pi * 1e6) + 1.5 * 1.5 / 2e6;
  // Dynamics rows t = 2, 3: input (x1, x0), (x2, x1); output x2 - x1, x3 - x2.
  const double in[2][2] = {{s.X[1], s.X[0]}, {s.X[2], s.X[1]}};
  std::vector<double> KX(4);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      const double lin = in[r][0] * in[c][0] + in[r][1] * in[c][1];
      const double d2 = (in[r][0] - in[c][0]) * (in[r][0] - in[c][0]) +
                        (in[r][1] - in[c][1]) * (in[r][1] - in[c][1]);
      KX[r * 2 + c] = 0.5 * lin + 0.2 * std::exp(-1.5 * d2) + (r == c ? 0.05 : 0.0);
    }
  std::vector<double> out = {s.X[2] - s.X[1], s.X[3] - s.X[2]};
  double logdet_x;
  const auto kx = solve_logdet(KX, out, 2, logdet_x);
  const double quad_x = out[0] * kx[0] + out[1] * kx[1];
  const double v0 = s.X[1] - s.X[0];
  L += 0.5 * 2 * l2pi + 0.5 * logdet_x + 0.5 * quad_x +
       (l2pi + 0.5 * s.X[0] * s.X[0] + 0.5 * v0 * v0);
  L += std::log(0.5) + std::log(3.0) + std::log(0.2) + std::log(20.0);
  EXPECT_NEAR(gpdm_objective(s, GpdmConfig{}, nullptr), L, 1e-10);
}

TEST(Gpdm, ClosedFormScalesMinimiseTheObjective) {
  GpdmState s = small_state(true);
  const GpdmConfig config;
  s.w = gpdm_optimal_w(s, config);
  const double best = gpdm_objective(s, config, nullptr);
  for (std::size_t d = 0; d < s.w.size(); ++d) {
    for (double f : {0.98, 1.02}) {
      GpdmState t = s;
      t.w[d] *= f;
      EXPECT_GT(gpdm_objective(t, config, nullptr), best) << d << " " << f;
    }
  }
}

TEST(Gpdm, PcaStartHasUnitVarianceLatents) {
  const Gpdm g({cycle(40, 6, 13.0, 0.0)}, GpdmConfig{});
  const GpdmState& s = g.state();
  for (Index c = 0; c < 3; ++c) {
    double m = 0, v = 0;
    for (Index i = 0; i < s.N; ++i) m += s.X[i * 3 + c];
    m /= s.N;
    for (Index i = 0; i < s.N; ++i) v += (s.X[i * 3 + c] - m) * (s.X[i * 3 + c] - m);
    EXPECT_NEAR(m, 0.0, 1e-9);
    EXPECT_NEAR(v / (s.N - 1), 1.0, 1e-9);
  }
}

TEST(Gpdm, LearnsAndContinuesAPeriodicMotion) {
  // Two training sequences of a 12-frame cycle; the test prefix starts at a phase of its own.
  const double period = 12.0;
  GpdmConfig config;
  config.outer_iterations = 15;
  Gpdm g({cycle(36, 6, period, 0.0), cycle(30, 6, period, 5.0)}, config);
  const double start = g.objective();
  GpdmFitState fit;
  Index outer = 0;
  while (!g.fit_step(fit).stop) ++outer;
  EXPECT_LT(g.objective(), start - 10.0);
  const Frames whole = cycle(30 + 24, 6, period, 2.5);
  const Frames prefix = whole.slice_rows(0, 30);
  for (GpdmConditioning mode : {GpdmConditioning::kMap, GpdmConditioning::kNearest}) {
    const Frames pred = g.predict(prefix, 24, mode);
    ASSERT_EQ(pred.rows(), 24);
    double err = 0.0, still = 0.0;
    for (Index t = 0; t < 24; ++t)
      for (Index d = 0; d < 6; ++d) {
        const double truth = whole(30 + t, d);
        err += (pred(t, d) - truth) * (pred(t, d) - truth);
        still += (prefix(29, d) - truth) * (prefix(29, d) - truth);
      }
    // Two whole cycles ahead, the continuation stays far closer than standing still.
    EXPECT_LT(err, 0.1 * still) << (mode == GpdmConditioning::kMap ? "map" : "nearest");
  }
}

TEST(Gpdm, MapConditioningLowersTheObjectiveBelowTheNearestFrames) {
  GpdmConfig config;
  config.outer_iterations = 5;
  Gpdm g({cycle(30, 4, 10.0, 0.0)}, config);
  GpdmFitState fit;
  while (!g.fit_step(fit).stop) {
  }
  const Frames prefix = cycle(12, 4, 10.0, 1.3);
  auto joint_value = [&](const std::vector<double>& latents) {
    GpdmState s = g.state();
    s.starts.push_back(s.N);
    for (Index t = 0; t < prefix.rows(); ++t)
      for (Index d = 0; d < 4; ++d) s.Y.push_back(prefix(t, d) - g.mean()[d]);
    s.N += prefix.rows();
    s.X.insert(s.X.end(), latents.begin(), latents.end());
    return gpdm_objective(s, config, nullptr);
  };
  const double nearest = joint_value(g.condition(prefix, GpdmConditioning::kNearest));
  const double map = joint_value(g.condition(prefix, GpdmConditioning::kMap));
  EXPECT_LT(map, nearest - 1.0);
}

TEST(Gpdm, PrefixObjectiveEqualsTheJointObjectiveAndItsGradient) {
  for (bool second_order : {true, false}) {
    GpdmConfig config{.second_order = second_order};
    config.outer_iterations = 3;
    Gpdm g({cycle(20, 4, 9.0, 0.0), cycle(17, 4, 9.0, 2.0)}, config);
    GpdmFitState fit;
    while (!g.fit_step(fit).stop) {
    }
    const Frames prefix = cycle(7, 4, 9.0, 4.2);
    std::mt19937 gen(3);
    std::vector<double> x = testing::random_vector(7 * 3, gen, 1.0);
    GpdmState joint = g.state();
    joint.starts.push_back(joint.N);
    for (Index t = 0; t < prefix.rows(); ++t)
      for (Index d = 0; d < 4; ++d) joint.Y.push_back(prefix(t, d) - g.mean()[d]);
    joint.N += prefix.rows();
    joint.X.insert(joint.X.end(), x.begin(), x.end());
    GpdmGradient full;
    const double expected = gpdm_objective(joint, config, &full);
    GpdmPrefixObjective objective(g, prefix);
    std::vector<double> grad(x.size());
    EXPECT_NEAR(objective(x, grad), expected, 1e-9 * std::abs(expected)) << second_order;
    EXPECT_NEAR(objective(x, {}), expected, 1e-9 * std::abs(expected)) << second_order;
    const std::size_t offset = g.state().X.size();
    for (std::size_t i = 0; i < x.size(); ++i)
      EXPECT_NEAR(grad[i], full.dX[offset + i], 1e-7 * (1.0 + std::abs(full.dX[offset + i])))
          << second_order << " " << i;
  }
}

TEST(Gpdm, RejectsTooShortSequencesAndPrefixes) {
  EXPECT_TRUE(testing::throws_error([] { Gpdm({cycle(2, 3, 5.0, 0.0)}, GpdmConfig{}); },
                                    ErrorKind::kInvalidArgument, "at least 3"));
  GpdmConfig config;
  config.outer_iterations = 1;
  Gpdm g({cycle(20, 3, 7.0, 0.0)}, config);
  GpdmFitState fit;
  g.fit_step(fit);
  EXPECT_TRUE(testing::throws_error(
      [&] { g.predict(cycle(2, 3, 7.0, 0.0), 5, GpdmConditioning::kNearest); },
      ErrorKind::kInvalidArgument, "at least 3"));
  EXPECT_TRUE(testing::throws_error(
      [&] { g.predict(cycle(5, 4, 7.0, 0.0), 5, GpdmConditioning::kNearest); }, ErrorKind::kShape,
      "expected 3"));
}

}  // namespace
}  // namespace erd::baselines
