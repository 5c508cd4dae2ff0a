#include "erd/data/normalization.h"

#include <gtest/gtest.h>

#include "erd/core/parallel.h"
#include "erd/data/h36m.h"

#include "tests/test_util.h"

namespace erd::data {
namespace {

TEST(NormStats, ArePopulationMeanAndStdWithTheStrictThreshold) {
  // dim 0: values 1, 3 -> mean 2, std 1 (population). dim 1: constant -> ignored.
  // dim 2: std 1.25e-4 is kept; dim 3: std 0.95e-4 is ignored (the rule is std < 1e-4).
  Frames a(1, 4, std::vector<float>{1.0f, 5.0f, 0.0f, 0.0f});
  Frames b(1, 4, std::vector<float>{3.0f, 5.0f, 2.5e-4f, 1.9e-4f});
  const Frames* seqs[] = {&a, &b};
  const NormStats s = compute_norm_stats(seqs);
  EXPECT_DOUBLE_EQ(s.mean[0], 2.0);
  EXPECT_DOUBLE_EQ(s.std[0], 1.0);
  EXPECT_DOUBLE_EQ(s.mean[1], 5.0);
  EXPECT_DOUBLE_EQ(s.std[1], 1.0);  // replaced
  EXPECT_EQ(s.used, (std::vector<Index>{0, 2}));
  EXPECT_EQ(s.ignored, (std::vector<Index>{1, 3}));
}

TEST(NormStats, RunningMomentsAgreeWithTheTwoPassStatistics) {
  // Sequences of different lengths and offsets far from zero, where E[x^2] - E[x]^2 would
  // lose digits; one dim constant, so it must come out ignored in both.
  std::vector<Frames> seqs;
  for (Index s = 0; s < 5; ++s) {
    Frames f(17 + 9 * s, 3);
    for (Index t = 0; t < f.rows(); ++t) {
      f(t, 0) = 1000.0f + std::sin(0.3f * static_cast<float>(t) + static_cast<float>(s));
      f(t, 1) = 0.25f;
      f(t, 2) = static_cast<float>(s) - 0.01f * static_cast<float>(t);
    }
    seqs.push_back(std::move(f));
  }
  std::vector<const Frames*> ptrs;
  RunningMoments running;
  for (const Frames& f : seqs) {
    ptrs.push_back(&f);
    running.add(f);
  }
  const NormStats exact = compute_norm_stats(ptrs);
  const NormStats streamed = running.stats();
  EXPECT_EQ(streamed.used, exact.used);
  EXPECT_EQ(streamed.ignored, exact.ignored);
  for (std::size_t d = 0; d < 3; ++d) {
    EXPECT_NEAR(streamed.mean[d], exact.mean[d], 1e-12 * std::abs(exact.mean[d]) + 1e-14);
    EXPECT_NEAR(streamed.std[d], exact.std[d], 1e-9 * exact.std[d]);
  }
  EXPECT_EQ(running.count(), 17 * 5 + 9 * 10);
  Frames other(2, 4);
  EXPECT_THROW(running.add(other), Error);
}

TEST(NormStats, NormalizeAndUnnormalizeRoundTrip) {
  Frames a(3, 2, std::vector<float>{1.0f, 7.0f, 2.0f, 7.0f, 4.0f, 7.0f});
  const Frames* seqs[] = {&a};
  const NormStats s = compute_norm_stats(seqs);
  const Frames n = normalize(a, s);
  ASSERT_EQ(n.cols(), 1);
  const Frames back = unnormalize(n, s);
  for (Index t = 0; t < 3; ++t) {
    EXPECT_NEAR(back(t, 0), a(t, 0), 1e-6);
    EXPECT_EQ(back(t, 1), 7.0f);  // ignored dim comes back as the mean
  }
  EXPECT_THROW(unnormalize(a, s), Error);
}

TEST(NormStats, RealTrainingSetHasThe54UsedDimsAndTheDocumentedValues) {
  ERD_REQUIRE_DATA(dir);
  const H36mDataset d(dir);
  auto ids = H36mDataset::sequences(standard_split().train, parse_actions("all"));
  std::erase_if(ids, [&](const SequenceId& id) { return !d.has(id); });
  NullProgress quiet;
  core::set_threads(2);
  const auto motions = d.load_all(ids, quiet);
  core::set_threads(1);
  std::vector<const Frames*> frames;
  Index total = 0;
  for (const auto& m : motions) {
    frames.push_back(&m.frames);
    total += m.frames.rows();
  }
  EXPECT_EQ(total, 362416);
  const NormStats s = compute_norm_stats(frames);
  std::vector<Index> used;
  for (auto [lo, hi] : std::vector<std::pair<int, int>>{{0, 9},
                                                        {12, 15},
                                                        {21, 24},
                                                        {27, 30},
                                                        {36, 47},
                                                        {51, 57},
                                                        {60, 62},
                                                        {75, 81},
                                                        {84, 86}}) {
    for (int d2 = lo; d2 <= hi; ++d2) used.push_back(d2);
  }
  EXPECT_EQ(s.used, used);
  EXPECT_EQ(s.ignored.size(), 45u);
  // docs/spec/protocol.md 1.5 (double accumulation), printed to 7 significant digits.
  const double mean[] = {-0.04823547,  0.2893716, 3.632031,    0.0003306053, -0.002633975,
                         0.0002155024, 0.4488594, 0.005613129, -0.09282649,  -0.7160116};
  const double stdv[] = {3.346731,   2.163805,  6.693833, 0.008685352, 0.01303944,
                         0.00555077, 0.4477709, 0.284939, 0.14691,     0.6181937};
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(s.mean[k], mean[k], 1e-6 * std::abs(mean[k]) + 1e-9) << k;
    EXPECT_NEAR(s.std[k], stdv[k], 1e-5 * stdv[k]) << k;
  }
}

}  // namespace
}  // namespace erd::data
