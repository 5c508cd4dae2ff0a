#include "erd/nn/cholesky.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "erd/nn/gemm.h"

#include "tests/test_util.h"

namespace erd::nn {
namespace {

// A random SPD matrix M M^T + n I, row-major.
std::vector<double> random_spd(Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> g;
  std::vector<double> M(static_cast<std::size_t>(n * n)), K(M.size(), 0.0);
  for (double& v : M) v = g(gen);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) {
      double s = i == j ? static_cast<double>(n) : 0.0;
      for (Index k = 0; k < n; ++k) s += M[i * n + k] * M[j * n + k];
      K[i * n + j] = s;
    }
  return K;
}

// log|K| by Gaussian elimination with partial pivoting: the slow, obvious reference.
double log_det_reference(std::vector<double> A, Index n) {
  double s = 0.0;
  for (Index c = 0; c < n; ++c) {
    Index p = c;
    for (Index r = c + 1; r < n; ++r)
      if (std::abs(A[r * n + c]) > std::abs(A[p * n + c])) p = r;
    for (Index k = 0; k < n; ++k) std::swap(A[c * n + k], A[p * n + k]);
    s += std::log(std::abs(A[c * n + c]));
    for (Index r = c + 1; r < n; ++r) {
      const double f = A[r * n + c] / A[c * n + c];
      for (Index k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
    }
  }
  return s;
}

TEST(Cholesky, SolvesInvertsAndGivesTheLogDeterminant) {
  for (Index n : {1, 7, 64}) {
    const std::vector<double> K = random_spd(n, static_cast<unsigned>(n));
    const Cholesky c = cholesky(K, n, "K");
    EXPECT_EQ(c.jitter(), 0.0);
    EXPECT_NEAR(c.log_det(), log_det_reference(K, n), 1e-9 * n) << n;
    // Solve against a known x with three right-hand sides.
    std::vector<double> x(static_cast<std::size_t>(n * 3)), b(x.size(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.3 * static_cast<double>(i));
    for (Index i = 0; i < n; ++i)
      for (Index r = 0; r < 3; ++r)
        for (Index k = 0; k < n; ++k) b[i * 3 + r] += K[i * n + k] * x[k * 3 + r];
    c.solve(b, 3);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(b[i], x[i], 1e-10) << n;
    std::vector<double> inv;
    c.inverse(inv);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) {
        double s = 0.0;
        for (Index k = 0; k < n; ++k) s += K[i * n + k] * inv[k * n + j];
        EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-10) << n << " " << i << " " << j;
        EXPECT_EQ(inv[i * n + j], inv[j * n + i]);
      }
  }
}

// OpenBLAS's parallel potrf blocks by the thread count; the factor, solves and inverse must
// be the same bits on one and two threads (docs/cli.md: --threads changes no result).
TEST(Cholesky, ResultsDoNotDependOnTheThreadCount) {
  const Index n = 600;
  const std::vector<double> K = random_spd(n, 3);
  std::vector<double> b(static_cast<std::size_t>(n * 2));
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::cos(0.1 * static_cast<double>(i));
  std::vector<double> b1 = b, b2 = b, inv1, inv2;
  set_gemm_threads(1);
  const Cholesky c1 = cholesky(K, n, "K");
  c1.solve(b1, 2);
  c1.inverse(inv1);
  set_gemm_threads(2);
  const Cholesky c2 = cholesky(K, n, "K");
  c2.solve(b2, 2);
  c2.inverse(inv2);
  set_gemm_threads(1);
  EXPECT_EQ(c1.log_det(), c2.log_det());
  EXPECT_EQ(b1, b2);
  EXPECT_EQ(inv1, inv2);
}

TEST(Cholesky, ASemidefiniteMatrixGetsJitter) {
  // Rank 1: v v^T with v = (1, 2, 3).
  const std::vector<double> K = {1, 2, 3, 2, 4, 6, 3, 6, 9};
  const Cholesky c = cholesky(K, 3, "K");
  EXPECT_GT(c.jitter(), 0.0);
  EXPECT_LE(c.jitter(), 1e-3 * 14.0 / 3.0);
}

TEST(Cholesky, AnIndefiniteMatrixIsANumericError) {
  const std::vector<double> K = {1, 0, 0, -1};
  EXPECT_TRUE(
      testing::throws_error([&] { cholesky(K, 2, "K_test"); }, ErrorKind::kNumeric, "K_test"));
}

TEST(Cholesky, AWrongSizeIsAShapeError) {
  const std::vector<double> K = {1, 0, 0};
  EXPECT_TRUE(
      testing::throws_error([&] { cholesky(K, 2, "K"); }, ErrorKind::kShape, "expected 2*2"));
}

}  // namespace
}  // namespace erd::nn
