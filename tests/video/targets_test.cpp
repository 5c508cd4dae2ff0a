#include "erd/video/targets.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace erd::video {
namespace {

TEST(Targets, TheBoxIsASquareAroundTheJointsAndTheCropAddsAnEighthEachSide) {
  const std::vector<Eigen::Vector2d> j = {{100, 200}, {140, 400}, {120, 300}};
  const PersonBox b = person_box(j);
  EXPECT_DOUBLE_EQ(b.side, 1.15 * 200);
  EXPECT_DOUBLE_EQ(b.centre().x(), 120);
  EXPECT_DOUBLE_EQ(b.centre().y(), 300);
  const PersonBox c = crop_of(b);
  EXPECT_DOUBLE_EQ(c.side, b.side * 4 / 3);
  EXPECT_NEAR(b.x0 - c.x0, c.side / 8, 1e-9);
}

TEST(Targets, EachJointPeaksInItsOwnCell) {
  const PersonBox box{0, 0, 120};  // 10 px a cell on 12x12
  const std::vector<Eigen::Vector2d> j = {{5, 5}, {114, 61}, {60.5, 33}};
  for (const auto& [n, sigma] : {std::pair<Index, double>{12, 1.0}, {6, 0.5}}) {
    const std::vector<float> h = heat_maps(j, box, n, sigma);
    ASSERT_EQ(h.size(), 3u * static_cast<std::size_t>(n * n));
    for (std::size_t k = 0; k < j.size(); ++k) {
      const auto first = h.begin() + static_cast<std::ptrdiff_t>(k * static_cast<std::size_t>(n * n));
      const auto best = std::max_element(first, first + n * n) - first;
      const Eigen::Vector2d g = to_grid(j[k], box, n);
      EXPECT_EQ(best, static_cast<Index>(g.y()) * n + static_cast<Index>(g.x())) << "joint " << k;
      EXPECT_LE(*std::max_element(first, first + n * n), 1.0f);
    }
  }
  // The peak value at a cell centre is exactly 1.
  EXPECT_FLOAT_EQ(heat_maps({{15, 25}}, box, 12, 1.0)[2 * 12 + 1], 1.0f);
}

TEST(Targets, VisibilityComparesTheBodyDepthWithTheJointsDepth) {
  std::vector<double> depth(4 * 4, 5000.0);
  depth[1 * 4 + 2] = 4000.0;  // something 1 m in front at pixel (2, 1)
  EXPECT_FALSE(joint_visible(depth, 4, {2.5, 1.5}, 5000.0, 3));  // an ankle behind it
  EXPECT_TRUE(joint_visible(depth, 4, {0.5, 0.5}, 5040.0, 3));   // within 50 + 20 mm
  EXPECT_TRUE(joint_visible(depth, 4, {0.5, 0.5}, 5150.0, 17));  // a shoulder inside the torso
  EXPECT_FALSE(joint_visible(depth, 4, {0.5, 0.5}, 5200.0, 3));
}

}  // namespace
}  // namespace erd::video
