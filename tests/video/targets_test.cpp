#include "erd/video/targets.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "erd/core/error.h"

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
      const auto first =
          h.begin() + static_cast<std::ptrdiff_t>(k * static_cast<std::size_t>(n * n));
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

namespace erd::video {
namespace {

// A standing figure walking along world x at 20 mm a frame, seen by a real camera.
std::vector<std::vector<Eigen::Vector3d>> walk(Index frames) {
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (Index t = 0; t < frames; ++t) {
    std::vector<Eigen::Vector3d> p(32);
    for (std::size_t j = 0; j < 32; ++j)
      p[j] = {20.0 * static_cast<double>(t) + 10.0 * static_cast<double>(j % 5),
              30.0 * static_cast<double>(j % 3), 50.0 * static_cast<double>(j)};
    poses.push_back(std::move(p));
  }
  return poses;
}

TEST(TrackerBox, IsDeterministicPerSeedAndDiffersFromTheTightBox) {
  const auto poses = walk(60);
  const Camera cam = h36m_camera(5, 2);
  const std::uint64_t a = tracker_stream(1, "S5/walking_1", 2),
                      b = tracker_stream(2, "S5/walking_1", 2);
  EXPECT_NE(a, b);
  EXPECT_NE(a, tracker_stream(1, "S5/walking_1", 3));
  const PersonBox tight = person_box(poses[40], cam);
  const PersonBox t1 = tracker_box(poses, 40, 1, cam, a), again = tracker_box(poses, 40, 1, cam, a);
  EXPECT_EQ(t1.x0, again.x0);
  EXPECT_EQ(t1.side, again.side);
  EXPECT_NE(t1.x0, tight.x0);
  EXPECT_NE(t1.side, tight.side);
  EXPECT_NE(tracker_box(poses, 40, 1, cam, b).x0, t1.x0);
  // Near the tight box: within a few drift deviations.
  EXPECT_LT((t1.centre() - tight.centre()).norm(), 0.3 * tight.side);
  EXPECT_NEAR(t1.side / tight.side, 1.0, 0.3);
  // Smooth in time: the next frame's box moves far less than the drift's size.
  const PersonBox next = tracker_box(poses, 41, 1, cam, a);
  EXPECT_LT((next.centre() - t1.centre()).norm(), 0.05 * tight.side);
}

TEST(TrackerBox, LagsBehindAMovingPersonByAboutItsLag) {
  const auto poses = walk(60);
  const Camera cam = h36m_camera(5, 2);
  TrackerModel still;
  still.drift = 0.0;
  still.jitter = 0.0;
  const PersonBox box = tracker_box(poses, 40, 1, cam, 7, still);
  const Eigen::Vector2d step =
      person_box(poses[40], cam).centre() - person_box(poses[39], cam).centre();
  const Eigen::Vector2d behind = person_box(poses[40], cam).centre() - box.centre();
  // The exponential mean of a steady motion trails it by sum k w_k / sum w_k = 1.47 steps (the
  // weights exp(-k / 2) down to 1 %, k = 0..9).
  EXPECT_NEAR(behind.dot(step) / step.squaredNorm(), 1.47, 0.05);
  // At a sequence's first frame there is nothing to lag: the tight box.
  const PersonBox first = tracker_box(poses, 0, 1, cam, 7, still);
  EXPECT_NEAR(first.x0, person_box(poses[0], cam).x0, 1e-9);
  // 50 fps poses with step 2 are tracked as the 25 fps ones.
  std::vector<std::vector<Eigen::Vector3d>> fine;
  for (const auto& p : poses) {
    fine.push_back(p);
    fine.push_back(p);
  }
  EXPECT_NEAR(tracker_box(fine, 80, 2, cam, 7, still).x0, box.x0, 1e-9);
  EXPECT_THROW(tracker_box(poses, 60, 1, cam, 7), Error);
}

}  // namespace
}  // namespace erd::video
