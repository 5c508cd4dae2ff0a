#include "erd/models/video_erd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "erd/core/error.h"
#include "tests/nn/gradcheck.h"

namespace erd::models {
namespace {

TEST(VideoErd, HasTheShapesOfItsHeader) {
  VideoErd erd({});
  EXPECT_EQ(erd.grid(), 12);
  EXPECT_EQ(erd.config().lstm_input(), 64 * (8 * 8 + 4 * 4));  // both CONV5s pooled 2 x 2
  // The encoder is conv1-5 of both scales (no conv6), then the LSTM and the decoder.
  EXPECT_FALSE(erd.params().find("fine.conv6.weight").has_value());
  EXPECT_TRUE(erd.params().find("coarse.conv5.bias").has_value());
  const auto w = erd.params().find("lstm.weight_ih_l0");
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(erd.params().entry(*w).shape, (std::vector<Index>{4 * 256, 5120}));
  EXPECT_EQ(erd.params().entry(*erd.params().find("decoder.2.weight")).shape,
            (std::vector<Index>{14 * 144, 512}));
  EXPECT_THROW(VideoErd(VideoErdConfig{14, 80}), Error);  // not a multiple of 32
}

TEST(VideoErd, CopiesTheDetectorsEncoderAndNothingElse) {
  TwoScalePoseCnn pf(2, 64, {4, 6, 6, 6, 6});
  Rng a(1), b(2);
  pf.init(a);
  VideoErd erd({2, 64, {4, 6, 6, 6, 6}, 5, 6});
  erd.init(b);
  const std::vector<float> before(erd.params().params().begin(), erd.params().params().end());
  erd.copy_encoder(pf);
  for (const auto& e : erd.params().entries()) {
    const float* now = erd.params().params().data() + e.offset;
    if (e.name.find(".conv") != std::string::npos) {
      const float* src = pf.params().param(*pf.params().find(e.name));
      for (Index i = 0; i < e.size; ++i) EXPECT_EQ(now[i], src[i]) << e.name;
    } else {
      for (Index i = 0; i < e.size; ++i) EXPECT_EQ(now[i], before[static_cast<std::size_t>(e.offset + i)]) << e.name;
    }
  }
  TwoScalePoseCnn other(2, 128, {4, 6, 6, 6, 6});
  EXPECT_THROW(erd.copy_encoder(other), Error);
}

// The analytic gradient of the whole network (encoder, pooling, LSTM over time, decoder) along
// random directions equals central differences of the loss (float, so a directional check
// with a stated tolerance; the ops are checked in double in tests/nn/).
class VideoErdGradient : public ::testing::TestWithParam<bool> {};

TEST_P(VideoErdGradient, ParameterGradientsMatchDirectionalDifferences) {
  VideoErd net({2, 64, {4, 6, 6, 6, 6}, 5, 6, GetParam()});
  ASSERT_EQ(net.grid(), 4);
  Rng rng(7);
  net.init(rng);
  // With the head the last decoder layer starts at zero; perturb it so that every path counts.
  if (GetParam())
    for (const char* name : {"decoder.2.weight", "decoder.2.bias"}) {
      const auto& e = net.params().entry(*net.params().find(name));
      for (Index i = 0; i < e.size; ++i) net.params().params()[static_cast<std::size_t>(e.offset + i)] = 0.1f * std::sin(1.0f + i);
    }
  const Index T = 3, B = 2, N = T * B;
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<float> fine(N * 3 * 64 * 64), coarse(N * 3 * 32 * 32), target(N * 2 * 4 * 4);
  for (auto& v : fine) v = u(gen);
  for (auto& v : coarse) v = u(gen);
  for (auto& v : target) v = u(gen) + 0.5f;
  auto loss_now = [&] {
    net.forward(fine.data(), coarse.data(), T, B);
    return net.loss(target.data());
  };
  erd::testing::expect_directional_gradients(net.params(), loss_now, [&] { net.backward(); }, gen);
  // The encoder's gradient is not zero: the loss reaches conv1 through the LSTM.
  const auto& e = net.params().entry(*net.params().find("fine.conv1.weight"));
  double s = 0;
  for (Index i = 0; i < e.size; ++i) s += std::abs(net.params().grads()[static_cast<std::size_t>(e.offset + i)]);
  EXPECT_GT(s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutTheHead, VideoErdGradient, ::testing::Bool());

// With the head and the last decoder layer at zero, the ERD copied from a detector gives the
// detector's maps exactly.
TEST(VideoErd, WithTheHeadItStartsAsTheDetectorItWasCopiedFrom) {
  TwoScalePoseCnn pf(2, 64, {4, 6, 6, 6, 6});
  Rng a(1), b(2);
  pf.init(a);
  VideoErd erd({2, 64, {4, 6, 6, 6, 6}, 5, 6, true});
  erd.init(b);
  erd.copy_encoder(pf);
  EXPECT_TRUE(erd.params().find("coarse.conv6.weight").has_value());
  const Index T = 3, N = T * 2;
  std::mt19937 gen(9);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<float> fine(N * 3 * 64 * 64), coarse(N * 3 * 32 * 32);
  for (auto& v : fine) v = u(gen);
  for (auto& v : coarse) v = u(gen);
  const float* want = pf.forward(fine.data(), coarse.data(), N);
  const std::vector<float> expected(want, want + N * 2 * 16);
  const float* got = erd.forward(fine.data(), coarse.data(), T, 2);
  for (Index i = 0; i < N * 2 * 16; ++i) ASSERT_EQ(got[i], expected[static_cast<std::size_t>(i)]) << i;
  // Without the head the same copy gives other maps: the decoder makes them from the LSTM.
  VideoErd plain({2, 64, {4, 6, 6, 6, 6}, 5, 6});
  plain.init(b);
  plain.copy_encoder(pf);
  EXPECT_NE(plain.forward(fine.data(), coarse.data(), T, 2)[0], expected[0]);
}

// Causality: the maps of step t depend on the frames up to t only.
TEST(VideoErd, IsCausalInTime) {
  VideoErd net({2, 64, {4, 6, 6, 6, 6}, 5, 6});
  Rng rng(3);
  net.init(rng);
  const Index T = 4, img = 3 * 64 * 64, cimg = 3 * 32 * 32, M = 2 * 16;
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<float> fine(T * img), coarse(T * cimg);
  for (auto& v : fine) v = u(gen);
  for (auto& v : coarse) v = u(gen);
  const float* m = net.forward(fine.data(), coarse.data(), T, 1);
  const std::vector<float> first(m, m + T * M);
  for (Index i = 2 * img; i < 3 * img; ++i) fine[static_cast<std::size_t>(i)] += 0.3f;  // change frame 2
  m = net.forward(fine.data(), coarse.data(), T, 1);
  for (Index i = 0; i < 2 * M; ++i) EXPECT_EQ(m[i], first[static_cast<std::size_t>(i)]);
  double changed = 0;
  for (Index i = 2 * M; i < T * M; ++i) changed += std::abs(m[i] - first[static_cast<std::size_t>(i)]);
  EXPECT_GT(changed, 0.0);
}

}  // namespace
}  // namespace erd::models
