#include "erd/nn/linear.h"

#include <gtest/gtest.h>

#include "tests/nn/gradcheck.h"

namespace erd::nn {
namespace {

using erd::testing::dot;
using erd::testing::expect_gradient;
using erd::testing::random_vector;

TEST(Linear, ComputesXTimesWTransposedPlusBias) {
  const std::vector<double> x = {1, 2};              // [1, 2]
  const std::vector<double> w = {1, 0, 0, 1, 1, 1};  // [3, 2]
  const std::vector<double> b = {0.5, -0.5, 0};
  std::vector<double> y(3);
  linear_forward(x.data(), w.data(), b.data(), 1, 2, 3, y.data());
  EXPECT_EQ(y, (std::vector<double>{1.5, 1.5, 3}));
}

TEST(Linear, GradientsMatchFiniteDifferences) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 gen(seed);
    const Index N = 3, I = 5, O = 4;
    auto x = random_vector(N * I, gen), w = random_vector(O * I, gen), b = random_vector(O, gen);
    const auto R = random_vector(N * O, gen);
    auto loss = [&] {
      std::vector<double> y(N * O);
      linear_forward(x.data(), w.data(), b.data(), N, I, O, y.data());
      return dot(y, R);
    };
    std::vector<double> dx(x.size()), dw(w.size()), db(b.size());
    linear_backward(R.data(), x.data(), w.data(), N, I, O, dx.data(), dw.data(), db.data());
    expect_gradient("dx", x, dx, loss);
    expect_gradient("dw", w, dw, loss);
    expect_gradient("db", b, db, loss);
  }
}

TEST(Linear, BackwardAccumulates) {
  std::vector<double> x = {1}, w = {2}, dy = {3}, dx = {10}, dw = {10}, db = {10};
  linear_backward(dy.data(), x.data(), w.data(), 1, 1, 1, dx.data(), dw.data(), db.data());
  EXPECT_EQ(dx[0], 16);
  EXPECT_EQ(dw[0], 13);
  EXPECT_EQ(db[0], 13);
}

TEST(Relu, GradientMatchesFiniteDifferencesAwayFromTheKink) {
  std::mt19937 gen(4);
  auto x = random_vector(40, gen);
  for (auto& v : x) v += v > 0 ? 0.1 : -0.1;  // finite differences mislead within eps of 0
  const auto R = random_vector(40, gen);
  auto loss = [&] {
    std::vector<double> y(40);
    relu_forward(x.data(), 40, y.data());
    return dot(y, R);
  };
  std::vector<double> y(40), dx(40);
  relu_forward(x.data(), 40, y.data());
  relu_backward(R.data(), y.data(), 40, dx.data());
  expect_gradient("dx", x, dx, loss);
}

}  // namespace
}  // namespace erd::nn
