#include "erd/train/trainer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/data/h36m.h"
#include "erd/data/normalization.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

std::vector<Frames> sine_streams(Index count, Index length, Index D) {
  std::vector<Frames> out;
  for (Index s = 0; s < count; ++s) {
    Frames f(length, D);
    for (Index t = 0; t < length; ++t) {
      for (Index d = 0; d < D; ++d) f(t, d) = std::sin(0.2f * t + s + 0.7f * d);
    }
    out.push_back(std::move(f));
  }
  return out;
}

models::ErdConfig small_config() {
  models::ErdConfig c;
  c.input_dims = 3;
  c.encoder = {{8, true}, {8, false}};
  c.lstm = {8, 8};
  c.decoder = {{8, true}, {4, true}};
  return c;
}

TrainConfig small_train() {
  TrainConfig t;
  t.windows = {12, 2, 5};
  t.batch = 4;
  t.iterations = 6;
  t.lr = {1e-2, {{3, 0.5}}};
  t.noise = {{0, 0.0}, {2, 0.1}};
  t.seed = 9;
  return t;
}

TEST(Windows, FollowTheReferenceRule) {
  // n = 40, first 2, length 12, stride 5: starts 2, 7, 12, 17, 22 (22 + 12 + 1 < 40), not 27.
  const auto w = make_windows(data::MemoryStreams(sine_streams(1, 40, 3)), {12, 2, 5});
  ASSERT_EQ(w.size(), 5u);
  EXPECT_EQ(w.back().start, 22);
}

// Two sine streams of 40 frames, windows of 12 every 5 frames from frame 2, in epoch 0's order.
struct TwoStreamWindows {
  std::vector<Frames> streams = sine_streams(2, 40, 3);
  data::MemoryStreams source{streams};
  WindowSpec spec{12, 2, 5};
  std::vector<Window> w = make_windows(source, spec);
  std::vector<Index> order = epoch_order(static_cast<Index>(w.size()), 1, 0);
};

TEST(Windows, BatchesAreNextFrameTargetsAndNoiseTouchesInputsOnly) {
  const TwoStreamWindows f;
  const auto& [streams, source, spec, w, order] = f;
  std::vector<float> x(12 * 2 * 3), y(x.size()), xn(x.size()), yn(x.size());
  fill_batch(source, w, order, 0, 2, spec, 0.0, 0.0, 1, 0, x.data(), y.data());
  fill_batch(source, w, order, 0, 2, spec, 0.5, 0.0, 1, 0, xn.data(), yn.data());
  const Window& first = w[order[0]];
  for (Index t = 0; t < 12; ++t) {
    EXPECT_EQ(x[(t * 2) * 3], streams[first.stream](first.start + t, 0));
    EXPECT_EQ(y[(t * 2) * 3], streams[first.stream](first.start + t + 1, 0));
  }
  EXPECT_EQ(y, yn);
  Index noisy_frames = 0;
  for (Index r = 0; r < 24; ++r) noisy_frames += x[r * 3] != xn[r * 3];
  EXPECT_GT(noisy_frames, 4);  // about half of 24
  EXPECT_LT(noisy_frames, 20);
}

TEST(Windows, PostureJitterShiftsAWholeWindowAndLeavesTheNoiseAsItWas) {
  const TwoStreamWindows f;
  const auto& [streams, source, spec, w, order] = f;
  const Index L = 12, B = 2, D = 3;
  std::vector<float> x(L * B * D), y(x.size()), xj(x.size()), yj(x.size());
  fill_batch(source, w, order, 0, B, spec, 0.5, 0.0, 1, 0, x.data(), y.data());
  fill_batch(source, w, order, 0, B, spec, 0.5, 0.3, 1, 0, xj.data(), yj.data());
  std::vector<float> offsets;
  for (Index b = 0; b < B; ++b) {
    for (Index d = 0; d < D; ++d) {
      const float offset = yj[b * D + d] - y[b * D + d];
      EXPECT_NE(offset, 0.0f);
      offsets.push_back(offset);
      for (Index t = 0; t < L; ++t) {
        const Index r = (t * B + b) * D + d;
        // The same offset on every frame, inputs and targets, on top of the same noise.
        EXPECT_NEAR(yj[r] - y[r], offset, 1e-6);
        EXPECT_NEAR(xj[r] - x[r], offset, 1e-6);
      }
    }
  }
  // One draw per window and dim, not one per batch.
  EXPECT_NE(offsets[0], offsets[D]);
}

TEST(Windows, EpochOrderIsAPermutationThatChangesWithTheEpoch) {
  auto a = epoch_order(50, 3, 0), b = epoch_order(50, 3, 1);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, epoch_order(50, 3, 0));
  std::sort(a.begin(), a.end());
  for (Index i = 0; i < 50; ++i) EXPECT_EQ(a[i], i);
}

TEST(NoiseSchedule, IsTheReferenceCurriculum) {
  const TrainConfig c;
  EXPECT_EQ(noise_at(c, 0), 1e-5);
  EXPECT_EQ(noise_at(c, 249), 1e-5);
  EXPECT_EQ(noise_at(c, 250), 0.01);
  EXPECT_EQ(noise_at(c, 3300), 0.7);
}

std::vector<float> train_params(int steps, std::uint64_t seed) {
  models::ErdModel model(small_config());
  Rng rng(seed);
  model.init(rng);
  TrainConfig t = small_train();
  t.seed = seed;
  Trainer trainer(model, sine_streams(3, 40, 3), t);
  for (int i = 0; i < steps; ++i) trainer.step();
  return {model.params().params().begin(), model.params().params().end()};
}

TEST(Trainer, IsBitwiseDeterministicForASeed) {
  EXPECT_EQ(train_params(6, 1), train_params(6, 1));
  EXPECT_NE(train_params(6, 1), train_params(6, 2));
}

TEST(Trainer, ResumingFromItsStateContinuesExactly) {
  // Run A: 6 steps. Run B: 3 steps, then a fresh model and trainer get the parameters,
  // the optimiser buffer and the state (what a checkpoint holds), and run 3 more.
  const auto a = train_params(6, 4);
  models::ErdModel m1(small_config());
  Rng rng(4);
  m1.init(rng);
  TrainConfig t = small_train();
  t.seed = 4;
  Trainer t1(m1, sine_streams(3, 40, 3), t);
  for (int i = 0; i < 3; ++i) t1.step();
  models::ErdModel m2(small_config());
  std::copy(m1.params().params().begin(), m1.params().params().end(), m2.params().params().begin());
  Trainer t2(m2, sine_streams(3, 40, 3), t);
  t2.sgd().velocity = t1.sgd().velocity;
  t2.restore(t1.state());
  while (!t2.done()) t2.step();
  EXPECT_EQ(std::vector<float>(m2.params().params().begin(), m2.params().params().end()), a);
}

TEST(Trainer, LowersTheLoss) {
  models::ErdConfig c = small_config();
  c.lstm = {16, 16};
  c.decoder = {{16, true}};
  models::ErdModel model(c);
  Rng rng(3);
  model.init(rng);
  TrainConfig t = small_train();
  t.iterations = 400;
  t.optimizer = "adam";
  t.lr = {1e-2, {}};
  t.noise = {{0, 0.0}};
  Trainer trainer(model, sine_streams(3, 40, 3), t);
  const double first = trainer.step().loss;
  double last = first;
  while (!trainer.done()) last = trainer.step().loss;
  EXPECT_LT(last, 0.2 * first);
}

TEST(Trainer, StopsOnANonFiniteLoss) {
  models::ErdModel model(small_config());
  Rng rng(3);
  model.init(rng);
  auto streams = sine_streams(3, 40, 3);
  for (auto& s : streams) s(20, 1) = std::nanf("");
  TrainConfig t = small_train();
  Trainer trainer(model, streams, t);
  const std::vector<float> before(model.params().params().begin(), model.params().params().end());
  try {
    for (int i = 0; i < 10; ++i) trainer.step();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumeric);
    EXPECT_NE(std::string(e.what()).find("iteration 1: loss is not finite"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(std::vector<float>(model.params().params().begin(), model.params().params().end()),
            before);
}

TEST(Windows, TheReferenceRecipeGives822WindowsOnTheRealDataSet) {
  ERD_REQUIRE_DATA(dir);
  // docs/spec/protocol.md 7.4: walking, eating, smoking; subjects 1, 6, 7, 8, 9, 11; both phases.
  const data::H36mDataset d(dir);
  std::vector<Frames> streams;
  for (const auto& id : data::H36mDataset::sequences(data::standard_split().train,
                                                     {"walking", "eating", "smoking"})) {
    if (!d.has(id)) continue;
    const data::Motion m = d.load(id);
    for (Index phase = 0; phase < 2; ++phase)
      streams.push_back(data::subsample(m, 2, phase).frames);
  }
  EXPECT_EQ(make_windows(data::MemoryStreams(std::move(streams)), WindowSpec{}).size(), 822u);
}

}  // namespace
}  // namespace erd::train
