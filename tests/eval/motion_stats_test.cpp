#include "erd/eval/motion_stats.h"

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::eval {
namespace {

// Pose A is the rest pose; pose B bends the right hip (exp-map dims 6-8) and the left knee
// (dim 21) so that several joints move.
Frames pose_b() {
  Frames b(1, 99, 0.0f);
  b(0, 6) = 0.4f;
  b(0, 8) = -0.2f;
  b(0, 21) = 0.7f;
  return b;
}

Frames alternating(Index n) {
  const Frames b = pose_b();
  Frames out(n, 99, 0.0f);
  for (Index t = 1; t < n; t += 2)
    for (Index d = 0; d < 99; ++d) out(t, d) = b(0, d);
  return out;
}

TEST(MotionStats, AStillPoseHasNoSpeedOrAcceleration) {
  const Frames still(10, 99, 0.0f);
  EXPECT_EQ(mean_joint_speed(still, 25.0), 0.0);
  EXPECT_EQ(mean_joint_acceleration(still, 25.0), 0.0);
  EXPECT_EQ(nearest_pose_distance(still, {still}, 1), 0.0);
}

TEST(MotionStats, HoppingBetweenTwoPosesIsFastAndJerky) {
  // A, B, A, B, ...: every step moves each joint by |B - A| (the mean of which is the
  // distance of B to the database {A}), and every second difference is 2 (A - B).
  const Frames hop = alternating(9);
  const double step = nearest_pose_distance(pose_b(), {Frames(1, 99, 0.0f)}, 1);
  ASSERT_GT(step, 10.0);  // mm: the pose really moves
  EXPECT_NEAR(mean_joint_speed(hop, 25.0), step * 25.0, 1e-9 * step);
  EXPECT_NEAR(mean_joint_acceleration(hop, 25.0), 2.0 * step * 25.0 * 25.0, 1e-9 * step);
  // The frame rate scales speed linearly and acceleration quadratically.
  EXPECT_NEAR(mean_joint_acceleration(hop, 50.0), 4.0 * mean_joint_acceleration(hop, 25.0), 1e-6);
}

TEST(MotionStats, TooFewFramesAreRefused) {
  EXPECT_THROW(mean_joint_speed(Frames(1, 99, 0.0f), 25.0), Error);
  EXPECT_THROW(mean_joint_acceleration(Frames(2, 99, 0.0f), 25.0), Error);
}

}  // namespace
}  // namespace erd::eval
