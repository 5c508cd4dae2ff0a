// Figure 5's panels (render/stick_panel.h): the crop enlarged 2x, the joints drawn where the
// window places them, the left limbs blue and the right limbs orange.
#include "erd/render/stick_panel.h"

#include <vector>

#include <gtest/gtest.h>

namespace erd::render {
namespace {

bool same(const io::Rgb& a, const io::Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

TEST(StickPanel, EnlargesTheCropAndColoursTheSides) {
  constexpr Index S = 64;
  std::vector<float> planes(3 * S * S, 0.0f);  // mid grey
  // The window is 32 image px from (100, 200): one image px is 4 panel px.
  std::vector<Eigen::Vector2d> joints;
  for (int k = 0; k < 14; ++k) joints.emplace_back(100 + 4 + 4 * (k % 4), 200 + 6 + 4 * (k / 4));
  const io::Image p = stick_panel(planes.data(), S, {100, 200}, 32, joints, "");
  ASSERT_EQ(p.width(), 2 * S);
  ASSERT_EQ(p.height(), 2 * S);
  const auto at = [&](int k) {
    return p.at(static_cast<Index>(4 * (joints[k].x() - 100)),
                static_cast<Index>(4 * (joints[k].y() - 200)));
  };
  EXPECT_TRUE(same(at(0), {255, 255, 255}));                       // the head
  EXPECT_TRUE(same(at(2), {40, 110, 255}));                        // the left shoulder
  EXPECT_TRUE(same(at(3), {255, 140, 0}));                         // the right shoulder
  EXPECT_TRUE(same(at(12), {40, 110, 255}));                       // the left ankle
  EXPECT_TRUE(same(p.at(2 * S - 2, 2 * S - 2), {128, 128, 128}));  // the crop, untouched
}

}  // namespace
}  // namespace erd::render
