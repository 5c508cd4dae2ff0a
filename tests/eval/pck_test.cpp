#include "erd/eval/pck.h"

#include <gtest/gtest.h>

#include "erd/video/targets.h"

namespace erd::eval {
namespace {

TEST(Pck, CountsJointsWithinTheNormalisedRadius) {
  PckAccumulator acc(2);
  // Normaliser 100 px: errors 5, 15, 30 px in slot 0 and 0, 50 px in slot 1.
  acc.add(0, {105, 0}, {100, 0}, 100);
  acc.add(0, {0, 115}, {0, 100}, 100);
  acc.add(0, {30, 0}, {0, 0}, 100);
  acc.add(1, {7, 7}, {7, 7}, 100);
  acc.add(1, {0, 50}, {0, 0}, 100);
  EXPECT_EQ(acc.count(), 5);
  const auto all = acc.curve({0.0, 0.05, 0.1, 0.2, 0.3, 0.5});
  EXPECT_EQ(all, (std::vector<double>{0.2, 0.4, 0.4, 0.6, 0.8, 1.0}));  // <= radius counts
  const auto first = acc.curve({0.1, 0.3}, {0});
  EXPECT_NEAR(first[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(first[1], 1.0, 1e-12);
  EXPECT_EQ(pck_radii().size(), 51u);
  EXPECT_DOUBLE_EQ(pck_radii()[20], 0.2);
}

TEST(Pck, DecodesTheArgmaxCellCentreAndTheOracleCell) {
  const video::PersonBox box{100, 200, 120};  // 10 px cells on 12 x 12
  std::vector<float> map(144, 0.0f);
  map[3 * 12 + 7] = 1.0f;
  const Eigen::Vector2d p = video::map_argmax(map.data(), 12, box);
  EXPECT_DOUBLE_EQ(p.x(), 175.0);
  EXPECT_DOUBLE_EQ(p.y(), 235.0);
  EXPECT_EQ(video::cell_centre({179.9, 230.1}, box, 12), p);
  EXPECT_EQ(video::cell_centre({0, 0}, box, 12), Eigen::Vector2d(105, 205));  // clamped
}

}  // namespace
}  // namespace erd::eval
