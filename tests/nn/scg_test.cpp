#include "erd/nn/scg.h"

#include <cmath>

#include <gtest/gtest.h>

namespace erd::nn {
namespace {

TEST(Scg, MinimisesTheRosenbrockFunction) {
  const ScgObjective f = [](std::span<const double> x, std::span<double> g) {
    const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
    if (!g.empty()) {
      g[0] = -2.0 * a - 400.0 * x[0] * b;
      g[1] = 200.0 * b;
    }
    return a * a + 100.0 * b * b;
  };
  std::vector<double> x = {-1.2, 1.0};
  const ScgResult r = scg_minimize(f, x, {1000, 1e-8, 1e-12});
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.value, 1e-10);
  EXPECT_NEAR(x[0], 1.0, 1e-4);
  EXPECT_NEAR(x[1], 1.0, 1e-4);
  EXPECT_NEAR(r.first_value, 24.2, 1e-12);
}

TEST(Scg, SolvesAQuadraticInAboutDimensionSteps) {
  // f = 1/2 x^T A x - b^T x with A = diag(1..5): conjugate directions need ~5 accepted steps.
  const ScgObjective f = [](std::span<const double> x, std::span<double> g) {
    double v = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double a = static_cast<double>(i + 1);
      v += 0.5 * a * x[i] * x[i] - x[i];
      if (!g.empty()) g[i] = a * x[i] - 1.0;
    }
    return v;
  };
  std::vector<double> x(5, 0.0);
  const ScgResult r = scg_minimize(f, x, {40, 1e-10, 1e-14});
  EXPECT_TRUE(r.converged);
  for (std::size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], 1.0 / static_cast<double>(i + 1), 1e-6);
}

TEST(Scg, StopsAtTheCycleLimitAndReportsIt) {
  const ScgObjective f = [](std::span<const double> x, std::span<double> g) {
    if (!g.empty()) g[0] = 4.0 * x[0] * x[0] * x[0];
    return x[0] * x[0] * x[0] * x[0];
  };
  std::vector<double> x = {3.0};
  const ScgResult r = scg_minimize(f, x, {3, 1e-12, 1e-12});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.cycles, 3);
  EXPECT_LT(r.value, r.first_value);
  EXPECT_DOUBLE_EQ(r.value, f(x, {}));
}

}  // namespace
}  // namespace erd::nn
