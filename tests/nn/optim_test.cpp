#include "erd/nn/optim.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/nn/param_store.h"

namespace erd::nn {
namespace {

TEST(SgdMomentum, FollowsTheReferenceUpdate) {
  std::vector<float> p = {1.0f}, g = {2.0f};
  SgdMomentum sgd;
  sgd.momentum = 0.5;
  sgd.step(p, g, 0.1);  // v = -0.2, p = 0.8
  EXPECT_FLOAT_EQ(p[0], 0.8f);
  sgd.step(p, g, 0.1);  // v = -0.1 - 0.2 = -0.3, p = 0.5
  EXPECT_FLOAT_EQ(p[0], 0.5f);
}

TEST(Adam, FirstStepMovesEachParameterByTheLearningRate) {
  std::vector<float> p = {1.0f, -1.0f}, g = {0.3f, -7.0f};
  Adam adam;
  adam.step(p, g, 0.01);
  EXPECT_NEAR(p[0], 0.99f, 1e-6);
  EXPECT_NEAR(p[1], -0.99f, 1e-6);
}

TEST(ClipGlobalNorm, ScalesOnlyAboveTheThreshold) {
  std::vector<float> g = {3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(clip_global_norm(g, 10.0), 5.0);
  EXPECT_EQ(g, (std::vector<float>{3.0f, 4.0f}));
  EXPECT_DOUBLE_EQ(clip_global_norm(g, 2.5), 5.0);
  EXPECT_NEAR(global_norm(g), 2.5, 1e-6);
}

TEST(StepSchedule, DropsAfterEachBoundary) {
  const StepSchedule s{1e-3, {{1500, 0.1}, {4500, 0.1}}};
  EXPECT_DOUBLE_EQ(s.at(1500), 1e-3);
  EXPECT_NEAR(s.at(1501), 1e-4, 1e-15);
  EXPECT_NEAR(s.at(4501), 1e-5, 1e-15);
}

TEST(ParamStore, LaysTensorsOutBackToBackAndFindsThemByName) {
  ParamStore ps;
  const Index a = ps.add("a.weight", {2, 3});
  const Index b = ps.add("a.bias", {2});
  EXPECT_THROW(ps.add("a.bias", {1}), Error);
  ps.finalize();
  EXPECT_EQ(ps.size(), 8);
  EXPECT_EQ(ps.param(b) - ps.param(a), 6);
  EXPECT_EQ(ps.find("a.bias"), b);
  Rng rng(1);
  ps.init_uniform(a, 0.05, rng);
  for (Index k = 0; k < 6; ++k) EXPECT_LE(std::abs(ps.param(a)[k]), 0.05f);
  EXPECT_EQ(ps.param(b)[0], 0.0f);
}

}  // namespace
}  // namespace erd::nn
