#include "erd/nn/layer_norm.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/nn/dct.h"

#include "tests/nn/gradcheck.h"

namespace erd::nn {
namespace {

using erd::testing::dot;
using erd::testing::expect_gradient;
using erd::testing::random_vector;

TEST(LayerNorm, NormalisesEachRowThenScalesAndShifts) {
  const std::vector<double> x = {1, 2, 3, 4, -1, -1, -1, -1};  // [2, 4]
  const std::vector<double> gamma = {1, 1, 2, 2}, beta = {0, 0, 0, 1};
  std::vector<double> y(8), mean(2), rstd(2);
  layer_norm_forward(x.data(), gamma.data(), beta.data(), 2, 4, y.data(), mean.data(), rstd.data());
  EXPECT_DOUBLE_EQ(mean[0], 2.5);
  const double r = 1.0 / std::sqrt(1.25 + kLayerNormEps);  // population variance of 1..4
  EXPECT_NEAR(rstd[0], r, 1e-12);
  EXPECT_NEAR(y[0], -1.5 * r, 1e-12);
  EXPECT_NEAR(y[3], 2 * 1.5 * r + 1, 1e-12);
  // A constant row becomes beta (the eps keeps it finite).
  EXPECT_NEAR(y[4], 0.0, 1e-12);
  EXPECT_NEAR(y[7], 1.0, 1e-12);
}

TEST(LayerNorm, GradientsMatchFiniteDifferences) {
  for (unsigned seed : {1u, 2u}) {
    std::mt19937 gen(seed);
    const Index N = 3, D = 7;
    auto x = random_vector(N * D, gen), g = random_vector(D, gen), b = random_vector(D, gen);
    const auto R = random_vector(N * D, gen);
    auto loss = [&] {
      std::vector<double> y(N * D), m(N), r(N);
      layer_norm_forward(x.data(), g.data(), b.data(), N, D, y.data(), m.data(), r.data());
      return dot(y, R);
    };
    std::vector<double> y(N * D), m(N), r(N);
    layer_norm_forward(x.data(), g.data(), b.data(), N, D, y.data(), m.data(), r.data());
    std::vector<double> dx(x.size()), dg(g.size()), db(b.size());
    layer_norm_backward(R.data(), x.data(), g.data(), m.data(), r.data(), N, D, dx.data(),
                        dg.data(), db.data());
    expect_gradient("dx", x, dx, loss);
    expect_gradient("dgamma", g, dg, loss);
    expect_gradient("dbeta", b, db, loss);
  }
}

TEST(Dct, IsOrthonormalAndItsFirstRowIsTheMean) {
  const Index n = 50;
  const auto c = dct_matrix(n);
  for (Index a = 0; a < n; ++a) {
    for (Index b = 0; b < n; ++b) {
      double s = 0.0;
      for (Index i = 0; i < n; ++i) s += c[a * n + i] * c[b * n + i];
      EXPECT_NEAR(s, a == b ? 1.0 : 0.0, 1e-12) << a << "," << b;
    }
  }
  EXPECT_NEAR(c[0], 1.0 / std::sqrt(50.0), 1e-15);
  // numpy reference (LTD's get_dct_matrix): C[1][0] = sqrt(2/50) cos(pi / 100).
  EXPECT_NEAR(c[n], 0.2 * std::cos(3.141592653589793 / 100.0), 1e-15);
}

}  // namespace
}  // namespace erd::nn
