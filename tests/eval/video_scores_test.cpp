#include "erd/eval/video_scores.h"

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::eval {
namespace {

TEST(VideoScores, GroupsAndPartners) {
  const auto& g = video_joint_groups();
  const std::size_t lower = video_joint_group("lower limbs");
  EXPECT_EQ(g[lower].slots, (std::vector<Index>{8, 9, 10, 11, 12, 13}));
  EXPECT_EQ(g[video_joint_group("all")].slots, std::vector<Index>{});
  EXPECT_THROW(video_joint_group("feet"), Error);
  EXPECT_EQ(left_right_partner(0), -1);
  EXPECT_EQ(left_right_partner(1), -1);
  EXPECT_EQ(left_right_partner(2), 3);
  EXPECT_EQ(left_right_partner(13), 12);
  EXPECT_THROW(left_right_partner(14), Error);
}

TEST(VideoScores, LeftRightOutcomesAndTheConditionalRate) {
  const Eigen::Vector2d own(0, 0), partner(10, 0);
  // Normaliser 20: the radius is 4 px.
  EXPECT_EQ(limb_outcome({3, 0}, own, partner, 20), LimbOutcome::kCorrect);
  EXPECT_EQ(limb_outcome({7, 0}, own, partner, 20), LimbOutcome::kConfused);
  EXPECT_EQ(limb_outcome({5, 5}, own, partner, 20), LimbOutcome::kNeither);
  // Own and partner truths closer than the radius: within both counts as correct.
  EXPECT_EQ(limb_outcome({1, 0}, own, {2, 0}, 20), LimbOutcome::kCorrect);
  LeftRightCounts c;
  for (int i = 0; i < 3; ++i) c.add(LimbOutcome::kCorrect);
  c.add(LimbOutcome::kConfused);
  for (int i = 0; i < 4; ++i) c.add(LimbOutcome::kNeither);
  EXPECT_EQ(c.total(), 8);
  EXPECT_DOUBLE_EQ(c.confused_share(), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(c.conditional_rate(), 1.0 / 4.0);
  // Landing on neither limb more often lowers the share, not the conditional rate.
  for (int i = 0; i < 8; ++i) c.add(LimbOutcome::kNeither);
  EXPECT_DOUBLE_EQ(c.confused_share(), 1.0 / 16.0);
  EXPECT_DOUBLE_EQ(c.conditional_rate(), 1.0 / 4.0);
}

// A clip of 14 joints whose first `hits` slots are within the radius.
void add_clip(ClipHits& h, int hits) {
  h.next_clip();
  for (Index k = 0; k < 14; ++k) h.add(k, {k < hits ? 0.0 : 100.0, 0.0}, {0, 0}, 10);
}

TEST(VideoScores, ClipHitsCountPerGroup) {
  ClipHits h;
  add_clip(h, 10);  // slots 0-9 hit: the lower limbs' 8 and 9
  ASSERT_EQ(h.clips(), 1);
  EXPECT_EQ(h.hits(video_joint_group("all"))[0], 10);
  EXPECT_EQ(h.joints(video_joint_group("all"))[0], 14);
  EXPECT_EQ(h.hits(video_joint_group("lower limbs"))[0], 2);
  EXPECT_EQ(h.joints(video_joint_group("lower limbs"))[0], 6);
  ClipHits none;
  EXPECT_THROW(none.add(0, {0, 0}, {0, 0}, 1), Error);
}

TEST(VideoScores, PairedBootstrap) {
  const std::size_t all = video_joint_group("all");
  ClipHits a, b, c;
  for (int clip = 0; clip < 20; ++clip) {
    add_clip(a, 8);
    add_clip(b, 7);                      // a is one joint better on every clip
    add_clip(c, clip % 2 == 0 ? 9 : 7);  // as good as a on average, not clip by clip
  }
  const BootstrapInterval same = paired_bootstrap(a, a, all, 500, 1);
  EXPECT_EQ(same.difference, 0.0);
  EXPECT_EQ(same.low, 0.0);
  EXPECT_EQ(same.high, 0.0);
  EXPECT_EQ(same.p_not_above, 1.0);
  // Pairing: the same clips in both, so a constant gain has no spread at all.
  const BootstrapInterval better = paired_bootstrap(a, b, all, 500, 1);
  EXPECT_NEAR(better.difference, 1.0 / 14.0, 1e-12);
  EXPECT_NEAR(better.low, 1.0 / 14.0, 1e-12);
  EXPECT_NEAR(better.high, 1.0 / 14.0, 1e-12);
  EXPECT_EQ(better.p_not_above, 0.0);
  const BootstrapInterval mixed = paired_bootstrap(a, c, all, 2000, 1);
  EXPECT_NEAR(mixed.difference, 0.0, 1e-12);
  EXPECT_LT(mixed.low, 0.0);
  EXPECT_GT(mixed.high, 0.0);
  EXPECT_GT(mixed.p_not_above, 0.3);
  // Seeded: the same draws again.
  EXPECT_EQ(paired_bootstrap(a, c, all, 2000, 1).low, mixed.low);
  ClipHits shorter;
  add_clip(shorter, 8);
  EXPECT_THROW(paired_bootstrap(a, shorter, all, 10, 1), Error);
}

}  // namespace
}  // namespace erd::eval
