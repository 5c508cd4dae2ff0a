#include <gtest/gtest.h>

#include "erd/baselines/constant_velocity.h"
#include "erd/baselines/ngram.h"
#include "erd/baselines/zero_velocity.h"
#include "erd/core/parallel.h"
#include "erd/eval/protocol.h"

#include "tests/test_util.h"

namespace erd::baselines {
namespace {

Frames ramp(Index T, Index D, float start, float step) {
  Frames f(T, D);
  for (Index t = 0; t < T; ++t) {
    for (Index d = 0; d < D; ++d)
      f(t, d) = start + step * static_cast<float>(t) + static_cast<float>(d);
  }
  return f;
}

TEST(ZeroVelocity, RepeatsTheLastObservedFrame) {
  const Frames obs = ramp(5, 3, 0.0f, 1.0f);
  const Frames out = zero_velocity_predict(obs, 4);
  ASSERT_EQ(out.rows(), 4);
  for (Index t = 0; t < 4; ++t) {
    for (Index d = 0; d < 3; ++d) EXPECT_EQ(out(t, d), obs(4, d));
  }
  EXPECT_THROW(zero_velocity_predict(Frames(0, 3), 4), Error);
}

TEST(ConstantVelocity, ContinuesTheLastChange) {
  const Frames obs = ramp(5, 3, 0.0f, 0.5f);
  const Frames out = constant_velocity_predict(obs, 3);
  for (Index k = 1; k <= 3; ++k) {
    for (Index d = 0; d < 3; ++d)
      EXPECT_FLOAT_EQ(out(k - 1, d), obs(4, d) + 0.5f * static_cast<float>(k));
  }
  EXPECT_THROW(constant_velocity_predict(Frames(1, 3), 3), Error);
}

// Two training sequences; a query cut from the second one must find it and copy what follows.
TEST(NGram, FindsThePlantedWindowAndCopiesItsContinuation) {
  std::vector<Frames> train = {ramp(50, 8, 0.0f, 0.1f), ramp(60, 8, 100.0f, 0.3f)};
  Frames query = train[1].slice_rows(10, 20);  // last 6 frames are 24..29
  const NGram ngram(train, {6, 7});
  const auto m = ngram.match(query, 5);
  EXPECT_EQ(m.sequence, 1);
  EXPECT_EQ(m.start, 24);
  EXPECT_EQ(m.distance, 0.0);
  const Frames out = ngram.predict(query, 5);
  EXPECT_EQ(out, train[1].slice_rows(30, 5));
}

TEST(NGram, UsesOnlyTheFeatureDims) {
  std::vector<Frames> train = {ramp(30, 8, 0.0f, 0.1f)};
  Frames query = train[0].slice_rows(0, 12);
  for (Index t = 0; t < query.rows(); ++t) query(t, 0) = 1e6f;  // dim 0 is not a feature
  EXPECT_EQ(NGram(train, {6, 7}).match(query, 3).start, 6);
}

TEST(NGram, SkipsWindowsWithoutAFullContinuationAndKeepsTheFirstTie) {
  // A constant sequence: every window is at distance 0, so the first one wins; a window
  // needs its continuation inside the sequence.
  std::vector<Frames> train = {Frames(10, 8, 1.0f), Frames(40, 8, 1.0f)};
  const Frames query(6, 8, 1.0f);
  const NGram ngram(train, {6, 7});
  EXPECT_EQ(ngram.match(query, 4).sequence, 0);
  EXPECT_EQ(ngram.match(query, 4).start, 0);
  EXPECT_EQ(ngram.match(query, 5).sequence, 1);  // sequence 0 has only 10 - 6 = 4 frames after
  EXPECT_THROW(ngram.match(query, 40), Error);
  EXPECT_EQ(ngram.windows(), 5 + 35);
}

TEST(NGram, RejectsBadConfiguration) {
  EXPECT_THROW(NGram({}, {6}), Error);
  EXPECT_THROW(NGram({Frames(10, 8)}, {8}), Error);
  EXPECT_THROW(NGram({Frames(10, 8)}, {6}, NGramConfig{0}), Error);
  const NGram ngram({Frames(10, 8)}, {6});
  EXPECT_THROW(ngram.match(Frames(5, 8), 1), Error);  // fewer observed frames than the window
}

TEST(NGramFeatureDims, LeaveOutTheRootAndTheIgnoredDims) {
  data::NormStats s;
  s.used = {0, 3, 5, 6, 9, 12};
  EXPECT_EQ(ngram_feature_dims(s), (std::vector<Index>{6, 9, 12}));
}

TEST(Baselines, GiveBitwiseIdenticalResultsOnRepeatedAndParallelRunsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  const data::H36mDataset d(dir);
  NullProgress quiet;
  const eval::TestSet test = eval::load_test_set(d, {"walking", "eating"}, quiet);
  // A small 6-gram database (S1 walking) keeps this test fast.
  std::vector<Frames> train;
  for (int sub = 1; sub <= 2; ++sub) {
    const data::Motion m = d.load({1, "walking", sub});
    for (Index phase = 0; phase < 2; ++phase) train.push_back(data::subsample(m, 2, phase).frames);
  }
  std::vector<Index> features;
  for (Index k = 6; k < 99; ++k) features.push_back(k);
  const NGram ngram(train, features);
  const eval::Predictor predictors[] = {
      constant_velocity_predict,
      [&](const Frames& obs, Index n) { return ngram.predict(obs, n); },
  };
  for (const auto& p : predictors) {
    core::set_threads(1);
    const auto a = eval::evaluate(p, test, quiet);
    core::set_threads(2);
    const auto b = eval::evaluate(p, test, quiet);
    core::set_threads(1);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].mean_errors, b[i].mean_errors);
      EXPECT_GT(a[i].mean_errors[1], 0.0);
    }
  }
}

}  // namespace
}  // namespace erd::baselines
