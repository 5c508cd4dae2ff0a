#include "erd/nn/loss.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/nn/gradcheck.h"

namespace erd::nn {
namespace {

using erd::testing::expect_gradient;
using erd::testing::random_vector;

TEST(EuclideanLoss, IsTheSquaredErrorSummedOverTimeAndDimsPerSequence) {
  // T = 1, B = 2, D = 2: errors (1, 2) and (0, 3): (1 + 4 + 0 + 9) / 2 = 7.
  const std::vector<double> y = {1, 2, 0, 3}, t = {0, 0, 0, 0};
  std::vector<double> dy(4);
  EXPECT_DOUBLE_EQ(euclidean_loss(y.data(), t.data(), 1, 2, 2, dy.data()), 7.0);
  EXPECT_EQ(dy, (std::vector<double>{1, 2, 0, 3}));  // 2 e / B
}

TEST(EuclideanLoss, GradientMatchesFiniteDifferences) {
  std::mt19937 gen(2);
  auto y = random_vector(3 * 2 * 5, gen);
  const auto t = random_vector(y.size(), gen);
  std::vector<double> dy(y.size()), scratch(y.size());
  euclidean_loss(y.data(), t.data(), 3, 2, 5, dy.data());
  expect_gradient("dy", y, dy,
                  [&] { return euclidean_loss(y.data(), t.data(), 3, 2, 5, scratch.data()); });
}

TEST(GmmLoss, OneComponentIsTheGaussianNegativeLogLikelihood) {
  const GmmConfig cfg{1, 0.0};
  // D = 1: logit 0, mean 0.5, s = log(4) -> var 4; target 1.5.
  const std::vector<double> y = {0.0, 0.5, std::log(4.0)}, t = {1.5};
  std::vector<double> dy(3);
  const double expected = 0.5 * (std::log(2 * std::numbers::pi * 4.0) + 1.0 / 4.0);
  EXPECT_NEAR(gmm_loss(y.data(), t.data(), 1, 1, 1, cfg, dy.data()), expected, 1e-12);
}

TEST(GmmLoss, GradientMatchesFiniteDifferences) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 gen(seed);
    const GmmConfig cfg{3, 1e-2};
    const Index T = 2, B = 3, D = 4, O = gmm_output_size(3, D);
    auto y = random_vector(T * B * O, gen);
    const auto t = random_vector(T * B * D, gen);
    std::vector<double> dy(y.size()), scratch(y.size());
    gmm_loss(y.data(), t.data(), T, B, D, cfg, dy.data());
    expect_gradient("dy", y, dy,
                    [&] { return gmm_loss(y.data(), t.data(), T, B, D, cfg, scratch.data()); });
  }
}

TEST(GmmLoss, StaysFiniteForFarTargetsAndSharpComponents) {
  const GmmConfig cfg{2, 1e-4};
  // log-variance -30 (variance at the pad) and a target 100 standard deviations away.
  const std::vector<double> y = {0, 50, 0.0, 0.0, -30, -30}, t = {1.0};
  std::vector<double> dy(y.size());
  const double l = gmm_loss(y.data(), t.data(), 1, 1, 1, cfg, dy.data());
  EXPECT_TRUE(std::isfinite(l));
  for (double v : dy) EXPECT_TRUE(std::isfinite(v));
}

TEST(GmmDecode, MostProbableMeanAndSampling) {
  const GmmConfig cfg{2, 0.0};
  // Component 1 has the larger weight; D = 2.
  const std::vector<double> y = {0.0, 2.0, 1, 1, 5, 6, -50, -50, -50, -50};
  std::vector<double> f(2);
  gmm_most_probable_mean(y.data(), 2, cfg, f.data());
  EXPECT_EQ(f, (std::vector<double>{5, 6}));
  const double normals[2] = {1.0, -1.0};
  gmm_sample(y.data(), 2, cfg, 0.01, normals, f.data());  // u below weight 0 (0.12): component 0
  EXPECT_NEAR(f[0], 1.0, 1e-9);
  gmm_sample(y.data(), 2, cfg, 0.99, normals, f.data());
  EXPECT_NEAR(f[1], 6.0, 1e-9);
}

TEST(GmmDecode, TemperatureSharpensTheWeightsAndScalesTheVariances) {
  const GmmConfig cfg{2, 0.0};
  // Weights softmax(0, 2) = 0.119, 0.881; variances exp(0) = 1 (component 0), exp(2) (1).
  const std::vector<double> y = {0.0, 2.0, 1, 1, 5, 6, 0, 0, 2, 2};
  const double normals[2] = {1.0, -1.0};
  std::vector<double> f(2);
  // u = 0.05 picks component 0 at T = 1 (0.05 < 0.119) but not at T = 0.25, where its weight
  // is softmax(0, 8)[0] = 3.4e-4.
  gmm_sample(y.data(), 2, cfg, 0.05, normals, f.data(), 1.0);
  EXPECT_NEAR(f[0], 1.0 + 1.0, 1e-9);
  gmm_sample(y.data(), 2, cfg, 0.05, normals, f.data(), 0.25);
  EXPECT_NEAR(f[0], 5.0 + std::sqrt(std::exp(2.0) * 0.25), 1e-9);
  EXPECT_NEAR(f[1], 6.0 - std::sqrt(std::exp(2.0) * 0.25), 1e-9);
  EXPECT_THROW(gmm_sample(y.data(), 2, cfg, 0.05, normals, f.data(), 0.0), Error);
}

// The variances' own temperature: 0 takes the drawn component's mean (the mixture still
// chooses it at its own temperature); 4 doubles the deviation.
TEST(GmmDecode, TheVariancesHaveTheirOwnTemperature) {
  const GmmConfig cfg{2, 0.0};
  const std::vector<double> y = {0.0, 2.0, 1, 1, 5, 6, 0, 0, 2, 2};
  const double normals[2] = {1.0, -1.0};
  std::vector<double> f(2);
  gmm_sample(y.data(), 2, cfg, 0.05, normals, f.data(), GmmTemperature(1.0, 0.0));
  EXPECT_EQ(f, (std::vector<double>{1.0, 1.0}));  // component 0, its mean
  gmm_sample(y.data(), 2, cfg, 0.5, normals, f.data(), GmmTemperature(1.0, 0.0));
  EXPECT_EQ(f, (std::vector<double>{5.0, 6.0}));  // component 1, its mean
  gmm_sample(y.data(), 2, cfg, 0.5, normals, f.data(), GmmTemperature(1.0, 4.0));
  EXPECT_NEAR(f[0], 5.0 + 2.0 * std::sqrt(std::exp(2.0)), 1e-9);
  EXPECT_THROW(gmm_sample(y.data(), 2, cfg, 0.5, normals, f.data(), GmmTemperature(0.0, 1.0)),
               Error);
  EXPECT_THROW(gmm_sample(y.data(), 2, cfg, 0.5, normals, f.data(), GmmTemperature(1.0, -1.0)),
               Error);
}

}  // namespace
}  // namespace erd::nn
