#include "erd/render/skeleton_renderer.h"

#include <gtest/gtest.h>

#include "erd/io/image.h"
#include "erd/kinematics/forward_kinematics.h"

#include "tests/test_util.h"

namespace erd::render {
namespace {

// A T-pose: the upper arms rotated to point sideways (about z), the body facing the camera.
std::vector<Eigen::Vector3d> t_pose() {
  std::vector<float> frame(99, 0.0f);
  frame[kinematics::h36m_rotation_dim(17) + 2] = 1.5708f;   // LeftArm
  frame[kinematics::h36m_rotation_dim(25) + 2] = -1.5708f;  // RightArm
  auto p = kinematics::joint_positions_root_relative(kinematics::h36m_skeleton(), frame);
  for (auto& q : p) q.y() += 1000.0;  // feet near the floor
  return p;
}

// Counts pixels of a colour family in the left and right halves of the image.
std::pair<int, int> count(const io::Image& img, bool (*match)(io::Rgb)) {
  int left = 0, right = 0;
  for (Index y = 0; y < img.height(); ++y) {
    for (Index x = 0; x < img.width(); ++x) {
      if (match(img.at(x, y))) (x < img.width() / 2 ? left : right) += 1;
    }
  }
  return {left, right};
}

TEST(SkeletonRenderer, FrontalViewShowsTheBodysLeftOnTheViewersRight) {
  SkeletonRenderer r({200, 250});
  const auto pose = t_pose();
  const io::Image img = r.render(kinematics::h36m_skeleton(), pose, r.camera_for({pose}));
  const auto blue =
      count(img, [](io::Rgb c) { return c.b > 120 && c.b > c.r + 60; });  // left side colour
  const auto red =
      count(img, [](io::Rgb c) { return c.r > 120 && c.r > c.b + 60; });  // right side colour
  EXPECT_GT(blue.second, 10 * std::max(1, blue.first)) << blue.first << " " << blue.second;
  EXPECT_GT(red.first, 10 * std::max(1, red.second)) << red.first << " " << red.second;
  // The floor is drawn below the body and not above the head.
  EXPECT_NE(img.at(100, 245), (io::Rgb{250, 250, 250}));
  EXPECT_EQ(img.at(100, 2), (io::Rgb{250, 250, 250}));
}

TEST(SkeletonRenderer, NearerLimbsHideFartherOnes) {
  // Two joints on one line of sight: only the nearer bone's colour shows where they overlap.
  const kinematics::Skeleton s({{"Root", -1, {0, 0, 0}, kinematics::Side::kCentre},
                                {"LeftNear", 0, {0, 0, 0}, kinematics::Side::kLeft},
                                {"RightFar", 0, {0, 0, 0}, kinematics::Side::kRight}});
  SkeletonRenderer r({100, 100, 40.0, {255, 255, 255}, false});
  const std::vector<Eigen::Vector3d> p = {{0, 1000, 0}, {0, 1000, 300}, {0, 1000, -300}};
  // Draw the two bones as points along the view axis: the camera looks along -z.
  const Camera cam{{0, 1000, 3000}, {0, 1000, 0}, 300.0};
  const io::Image img = r.render(s, p, cam);
  const io::Rgb c = img.at(50, 50);
  EXPECT_GT(c.b, c.r) << int(c.r) << " " << int(c.b);
}

TEST(Png, RoundTripsAnImage) {
  erd::testing::TempDir tmp;
  io::Image img(7, 3, {1, 2, 3});
  img.at(6, 2) = {250, 0, 9};
  io::write_png(tmp.path() / "a.png", img);
  const io::Image back = io::read_png(tmp.path() / "a.png");
  EXPECT_EQ(back.width(), 7);
  EXPECT_EQ(back.pixels(), img.pixels());
  erd::testing::write_text(tmp.path() / "bad.png", "not a png");
  EXPECT_THROW(io::read_png(tmp.path() / "bad.png"), Error);
}

}  // namespace
}  // namespace erd::render
