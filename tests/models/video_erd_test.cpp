#include "erd/models/video_erd.h"

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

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
      for (Index i = 0; i < e.size; ++i)
        EXPECT_EQ(now[i], before[static_cast<std::size_t>(e.offset + i)]) << e.name;
    }
  }
  TwoScalePoseCnn other(2, 128, {4, 6, 6, 6, 6});
  EXPECT_THROW(erd.copy_encoder(other), Error);
}

// Random 64 px crops (and their 32 px halves) and targets of 2 clips of 3 frames, drawn from
// gen, and the loss of a network on them: the inputs of the gradient checks.
struct RandomClips {
  static constexpr Index T = 3, B = 2, N = T * B;
  std::vector<float> fine, coarse, target;
  explicit RandomClips(std::mt19937& gen)
      : fine(N * 3 * 64 * 64), coarse(N * 3 * 32 * 32), target(N * 2 * 4 * 4) {
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    for (auto& v : fine) v = u(gen);
    for (auto& v : coarse) v = u(gen);
    for (auto& v : target) v = u(gen) + 0.5f;
  }
  double loss(VideoErd& net) const {
    net.forward(fine.data(), coarse.data(), T, B);
    return net.loss(target.data());
  }
};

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
      for (Index i = 0; i < e.size; ++i)
        net.params().params()[static_cast<std::size_t>(e.offset + i)] = 0.1f * std::sin(1.0f + i);
    }
  std::mt19937 gen(3);
  const RandomClips clips(gen);
  auto loss_now = [&] { return clips.loss(net); };
  erd::testing::expect_directional_gradients(
      net.params(), loss_now, [&] { net.backward(); }, gen);
  // The encoder's gradient is not zero: the loss reaches conv1 through the LSTM.
  const auto& e = net.params().entry(*net.params().find("fine.conv1.weight"));
  double s = 0;
  for (Index i = 0; i < e.size; ++i)
    s += std::abs(net.params().grads()[static_cast<std::size_t>(e.offset + i)]);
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
  for (Index i = 0; i < N * 2 * 16; ++i)
    ASSERT_EQ(got[i], expected[static_cast<std::size_t>(i)]) << i;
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
  for (Index i = 2 * img; i < 3 * img; ++i)
    fine[static_cast<std::size_t>(i)] += 0.3f;  // change frame 2
  m = net.forward(fine.data(), coarse.data(), T, 1);
  for (Index i = 0; i < 2 * M; ++i) EXPECT_EQ(m[i], first[static_cast<std::size_t>(i)]);
  double changed = 0;
  for (Index i = 2 * M; i < T * M; ++i)
    changed += std::abs(m[i] - first[static_cast<std::size_t>(i)]);
  EXPECT_GT(changed, 0.0);
}

// The 1x1 reduction keeps CONV5's resolution: D = R * (8 * 8 + 4 * 4) at 64 px, and its four
// tensors exist only with it (the pooled network's files are as they were).
TEST(VideoErd, TheReductionFeedsTheLstmEveryConv5Position) {
  VideoErd reduced({2, 64, {4, 6, 6, 6, 6}, 5, 6, false, 3});
  EXPECT_EQ(reduced.config().lstm_input(), 3 * (8 * 8 + 4 * 4));
  EXPECT_EQ(reduced.params().entry(*reduced.params().find("reduce.fine.weight")).shape,
            (std::vector<Index>{3, 6, 1, 1}));
  EXPECT_EQ(reduced.params().entry(*reduced.params().find("lstm.weight_ih_l0")).shape,
            (std::vector<Index>{4 * 5, 240}));
  VideoErd pooled({2, 64, {4, 6, 6, 6, 6}, 5, 6});
  for (const auto& e : pooled.params().entries())
    EXPECT_EQ(e.name.find("reduce"), std::string::npos) << e.name;
  EXPECT_EQ(VideoErd({}).config().lstm_input(), 5120);  // the default is still the pooled 80 C
}

// The reduction path (1x1 convolutions, unpooled features into the LSTM) and the LSTM reset
// at every frame: gradients of the whole network, of the reduction's own tensors, and of the
// encoder behind them (reached only through the reduction), against directional differences.
struct RecipeCase {
  Index reduce;
  bool no_context;
};
class VideoErdRecipeGradient : public ::testing::TestWithParam<RecipeCase> {};

TEST_P(VideoErdRecipeGradient, ParameterGradientsMatchDirectionalDifferences) {
  VideoErd net({2, 64, {4, 6, 6, 6, 6}, 5, 6, false, GetParam().reduce, GetParam().no_context});
  // The seeds of VideoErdGradient: their inputs keep the max pooling away from ties (a kink).
  Rng rng(7);
  net.init(rng);
  std::mt19937 gen(3);
  const RandomClips clips(gen);
  auto loss_now = [&] { return clips.loss(net); };
  erd::testing::expect_directional_gradients(
      net.params(), loss_now, [&] { net.backward(); }, gen);
  std::vector<std::string> own = {"fine.conv5.weight", "coarse.conv5.weight", "lstm.weight_hh_l0"};
  if (GetParam().reduce > 0)
    own.insert(own.end(), {"reduce.fine.weight", "reduce.fine.bias", "reduce.coarse.weight",
                           "reduce.coarse.bias"});
  erd::testing::expect_directional_gradients(
      net.params(), loss_now, [&] { net.backward(); }, gen, 3, 2e-2, own);
  const auto& e = net.params().entry(*net.params().find("coarse.conv1.weight"));
  double s = 0;
  for (Index i = 0; i < e.size; ++i)
    s += std::abs(net.params().grads()[static_cast<std::size_t>(e.offset + i)]);
  EXPECT_GT(s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(ReductionAndNoContext, VideoErdRecipeGradient,
                         ::testing::Values(RecipeCase{3, false}, RecipeCase{3, true},
                                           RecipeCase{0, true}),
                         [](const ::testing::TestParamInfo<RecipeCase>& p) {
                           return "Reduce" + std::to_string(p.param.reduce) +
                                  (p.param.no_context ? "NoContext" : "Context");
                         });

// Without context the maps of frame t depend on frame t alone: changing every earlier frame
// (and a later one) leaves them unchanged to the bit, and they are those of frame t seen as a
// clip of its own; with context the same change reaches them.
TEST(VideoErd, WithoutContextFrameTDependsOnFrameTOnly) {
  for (Index reduce : {Index{0}, Index{3}}) {
    VideoErd net({2, 64, {4, 6, 6, 6, 6}, 5, 6, false, reduce, true});
    Rng rng(3);
    net.init(rng);
    const Index T = 4, B = 2, img = 3 * 64 * 64, cimg = 3 * 32 * 32, M = 2 * 16;
    std::mt19937 gen(5);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    std::vector<float> fine(T * B * img), coarse(T * B * cimg);
    for (auto& v : fine) v = u(gen);
    for (auto& v : coarse) v = u(gen);
    const float* m = net.forward(fine.data(), coarse.data(), T, B);
    const std::vector<float> first(m, m + T * B * M);
    // Frame t = 2 of clip 0 is slot 2 * B; change frames 0, 1 and 3 of every clip.
    for (Index t : {0, 1, 3})
      for (Index i = t * B * img; i < (t + 1) * B * img; ++i)
        fine[static_cast<std::size_t>(i)] += 0.3f;
    m = net.forward(fine.data(), coarse.data(), T, B);
    for (Index i = 2 * B * M; i < 3 * B * M; ++i)
      EXPECT_EQ(m[i], first[static_cast<std::size_t>(i)]) << reduce;
    double changed = 0;
    for (Index i = 0; i < B * M; ++i)
      changed += std::abs(m[i] - first[static_cast<std::size_t>(i)]);
    EXPECT_GT(changed, 0.0);
    // Frame 2 of clip 0 alone, a clip of one frame (another batch size: equal to rounding).
    m = net.forward(fine.data() + 2 * B * img, coarse.data() + 2 * B * cimg, 1, 1);
    for (Index i = 0; i < M; ++i)
      EXPECT_NEAR(m[i], first[static_cast<std::size_t>(2 * B * M + i)], 1e-5f) << reduce;
  }
  VideoErd with_context({2, 64, {4, 6, 6, 6, 6}, 5, 6});
  Rng rng(3);
  with_context.init(rng);
  const Index img = 3 * 64 * 64;
  std::vector<float> fine(2 * img, 0.1f), coarse(2 * img / 4, 0.1f);
  const float before = with_context.forward(fine.data(), coarse.data(), 2, 1)[2 * 16];
  for (Index i = 0; i < img; ++i) fine[static_cast<std::size_t>(i)] = -0.2f;
  EXPECT_NE(with_context.forward(fine.data(), coarse.data(), 2, 1)[2 * 16], before);
}

// A forecaster started from a labeller has the labeller's weights, every one; another
// architecture is refused.
TEST(VideoErd, CopyWeightsCopiesEveryWeightOfTheSameArchitecture) {
  const VideoErdConfig c{2, 64, {4, 6, 6, 6, 6}, 5, 6, true, 3};
  VideoErd labeller(c), forecaster(c);
  Rng a(1), b(2);
  labeller.init(a);
  forecaster.init(b);
  forecaster.copy_weights(labeller);
  ASSERT_EQ(forecaster.params().size(), labeller.params().size());
  for (Index i = 0; i < labeller.params().size(); ++i)
    ASSERT_EQ(forecaster.params().params()[static_cast<std::size_t>(i)],
              labeller.params().params()[static_cast<std::size_t>(i)]);
  VideoErd other({2, 64, {4, 6, 6, 6, 6}, 7, 6, true, 3});
  EXPECT_THROW(other.copy_weights(labeller), Error);
}

// The encoder is conv1-5 of both scales: not the head's conv6, not the reduction.
TEST(VideoErd, TheEncoderIsConv1To5OfBothScales) {
  EXPECT_TRUE(VideoErd::in_encoder("fine.conv1.weight"));
  EXPECT_TRUE(VideoErd::in_encoder("coarse.conv5.bias"));
  EXPECT_FALSE(VideoErd::in_encoder("fine.conv6.weight"));
  EXPECT_FALSE(VideoErd::in_encoder("reduce.fine.weight"));
  EXPECT_FALSE(VideoErd::in_encoder("lstm.weight_ih_l0"));
  VideoErd net({2, 64, {4, 6, 6, 6, 6}, 5, 6, true, 3});
  Index encoder = 0;
  for (const auto& e : net.params().entries())
    if (VideoErd::in_encoder(e.name)) encoder += e.size;
  Index ranged = 0;
  const auto ranges = net.encoder_ranges();
  for (const auto& [offset, size] : ranges) ranged += size;
  EXPECT_EQ(ranged, encoder);
  EXPECT_EQ(ranges.size(), 2u);  // each scale's conv1-5, its conv6 between them
}

}  // namespace
}  // namespace erd::models
