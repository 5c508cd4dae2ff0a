#include "erd/models/pose_cnn.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/nn/gradcheck.h"

namespace erd::models {
namespace {

TEST(PoseCnn, HasTheShapesOfTheVideoNotes) {
  TwoScalePoseCnn pf;
  const PoseCnn& fine = pf.fine();
  EXPECT_EQ(fine.config().grid(), 12);
  EXPECT_EQ(fine.config().features_side(), 16);
  EXPECT_EQ(pf.coarse().config().grid(), 6);
  // conv1 [32, 3, 5, 5] + 32, conv2 [64, 32, 5, 5] + 64, conv3-5 3x3, conv6 [14, 64, 5, 5] + 14.
  const Index expected = 32 * 75 + 32 + 64 * 800 + 64 + 96 * 576 + 96 + 96 * 864 + 96 + 64 * 864 +
                         64 + 14 * 64 * 25 + 14;
  EXPECT_EQ(fine.parameters(), expected);
  EXPECT_EQ(pf.params().entry(0).name, "fine.conv1.weight");
  EXPECT_EQ(pf.params().size(), expected + pf.coarse().parameters());
  nn::ParamStore store;
  EXPECT_THROW(PoseCnn(PoseCnnConfig{100, 14, {8, 8, 8, 8, 8}, 5}, "", store), Error);
}

// The whole two-scale detector: the analytic gradient along random directions of the
// parameters equals central differences of the loss (float, so a directional check with a
// stated tolerance; every op is also checked in double in tests/nn/conv_test.cpp).
TEST(TwoScalePoseCnn, ParameterGradientsMatchDirectionalDifferences) {
  TwoScalePoseCnn net(2, 48, {3, 4, 3, 3, 4});
  ASSERT_EQ(net.grid(), 2);
  Rng rng(7);
  net.init(rng);
  const Index N = 2;
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<float> fine(N * 3 * 48 * 48), coarse(N * 3 * 24 * 24), target(N * 2 * 2 * 2);
  for (auto& v : fine) v = u(gen);
  for (auto& v : coarse) v = u(gen);
  for (auto& v : target) v = u(gen) + 0.5f;
  auto loss_now = [&] {
    net.forward(fine.data(), coarse.data(), N);
    return net.loss(target.data());
  };
  erd::testing::expect_directional_gradients(
      net.params(), loss_now, [&] { net.backward(); }, gen);
}

}  // namespace
}  // namespace erd::models
