#include "erd/kinematics/forward_kinematics.h"

#include <random>

#include <gtest/gtest.h>

#include "erd/data/h36m.h"
#include "erd/kinematics/rotation.h"

#include "tests/test_util.h"

namespace erd::kinematics {
namespace {

std::vector<float> rest_frame() { return std::vector<float>(kH36mDims, 0.0f); }

TEST(H36mSkeleton, HasTheReferenceParentsAndNames) {
  const Skeleton& s = h36m_skeleton();
  ASSERT_EQ(s.size(), kH36mJoints);
  const Index parents[] = {-1, 0,  1,  2,  3,  4,  0,  6,  7,  8,  9,  0,  11, 12, 13, 14,
                           12, 16, 17, 18, 19, 20, 19, 22, 12, 24, 25, 26, 27, 28, 27, 30};
  for (Index j = 0; j < s.size(); ++j) EXPECT_EQ(s.joint(j).parent, parents[j]) << j;
  EXPECT_EQ(s.find("RightUpLeg"), 1);
  EXPECT_EQ(s.find("LeftForeArm"), 18);
  EXPECT_FALSE(s.find("Tail").has_value());
  for (Index j = 1; j < s.size(); ++j) {
    const bool right =
        s.joint(j).name.find("Right") != std::string::npos || s.joint(j).name.rfind("R_", 0) == 0;
    const bool left =
        s.joint(j).name.find("Left") != std::string::npos || s.joint(j).name.rfind("L_", 0) == 0;
    EXPECT_EQ(s.joint(j).side == Side::kRight, right) << s.joint(j).name;
    EXPECT_EQ(s.joint(j).side == Side::kLeft, left) << s.joint(j).name;
  }
}

TEST(Skeleton, RejectsAParentAfterItsChild) {
  EXPECT_THROW(Skeleton({{"a", -1, {0, 0, 0}, Side::kCentre},
                         {"b", 2, {0, 0, 0}, Side::kCentre},
                         {"c", 0, {0, 0, 0}, Side::kCentre}}),
               Error);
}

TEST(ForwardKinematics, RestPoseFacesPlusZWithRightOnMinusX) {
  const auto p = joint_positions_root_relative(h36m_skeleton(), rest_frame());
  EXPECT_NEAR(p[1].x(), -132.948591, 1e-9);  // right hip
  EXPECT_NEAR(p[6].x(), 132.948826, 1e-9);   // left hip
  EXPECT_GT(p[4].z(), p[3].z());             // toes in front of the ankle: facing +z
  EXPECT_GT(p[15].y(), 600.0);               // head end up
  EXPECT_LT(p[3].y(), -800.0);               // ankles down
  // The arm offsets all point along +y, so in the rest pose the arms are on the spine's
  // line; their sides show only once the shoulders rotate (see the real-data test).
}

TEST(ForwardKinematics, PreservesBoneLengthsForRandomPoses) {
  const Skeleton& s = h36m_skeleton();
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<float> frame(kH36mDims);
    for (auto& v : frame) v = u(gen);
    Eigen::Matrix3d root = expmap_to_rotmat({0.3, -1.0, 2.0});
    const auto p = joint_positions(s, frame, root, {10, 20, 30});
    for (Index j = 1; j < s.size(); ++j) {
      EXPECT_NEAR((p[j] - p[s.joint(j).parent]).norm(), s.joint(j).offset.norm(), 1e-9) << j;
    }
  }
}

TEST(ForwardKinematics, NegativeKneeAngleBendsTheKneeBackwards) {
  // docs/spec/protocol.md 8.2: -0.3 rad on the right knee puts the ankle behind it (toes are +z).
  auto frame = rest_frame();
  frame[h36m_rotation_dim(2)] = -0.3f;
  const auto p = joint_positions_root_relative(h36m_skeleton(), frame);
  const Eigen::Vector3d shin = p[3] - p[2];
  EXPECT_NEAR(shin.x(), 0.0, 1e-9);
  EXPECT_NEAR(shin.y(), -433.9, 0.05);
  EXPECT_NEAR(shin.z(), -134.2, 0.05);
}

TEST(ForwardKinematics, RootIncrementsIntegrateToATrajectory) {
  // Constant forward step in the root frame with a constant yaw increment walks a circle:
  // after a full turn the root is back at the start.
  const int n = 100;
  Frames f(n + 1, kH36mDims);
  for (Index t = 1; t <= n; ++t) {
    f(t, 2) = 10.0f;                                           // 10 mm forward per frame
    f(t, 4) = static_cast<float>(2.0 * std::numbers::pi / n);  // yaw about +y
  }
  const RootTrajectory traj = integrate_root(f);
  EXPECT_NEAR(traj.position[n].norm(), 0.0, 1e-3);
  EXPECT_GT(traj.position[n / 2].norm(), 300.0);  // diameter = 100 * 10 / pi = 318 mm
  EXPECT_LT((traj.rotation[n] - Eigen::Matrix3d::Identity()).norm(), 1e-5);
  // Heading changes keep the root on the horizontal plane.
  for (const auto& p : traj.position) EXPECT_NEAR(p.y(), 0.0, 1e-6);
}

TEST(ForwardKinematics, RealWalkingKeepsTheHeadUpAndTheAnklesDown) {
  ERD_REQUIRE_DATA(dir);
  const data::H36mDataset dataset(dir);
  const data::Motion m = data::subsample(dataset.load({5, "walking", 1}));
  ASSERT_EQ(m.frames.rows(), 1500);
  for (Index t : {0, 500, 1000}) {
    auto frame = m.frames.row(t);
    const auto p = joint_positions_root_relative(h36m_skeleton(), frame);
    EXPECT_EQ(p[0], Eigen::Vector3d::Zero());
    EXPECT_NEAR(p[1].x(), -132.9, 0.1);
    EXPECT_NEAR(p[15].y(), 640.0, 60.0) << t;
    EXPECT_LT(p[3].y(), -725.0) << t;
    EXPECT_GT(p[3].y(), -890.0) << t;
  }
  // Frontal view of the root frame (the body faces +z; a viewer on +z looking at -z sees
  // the body's right on the viewer's left, at smaller x): in every frame each joint the
  // names call right is left of its left twin.
  const Skeleton& s = h36m_skeleton();
  // (Feet are left out: in walking they cross the midline, up to 250 mm.)
  const Index pairs[][2] = {{1, 6}, {2, 7}, {25, 17}, {26, 18}, {27, 19}};  // right, left
  for (Index t = 0; t < m.frames.rows(); t += 5) {
    const auto p = joint_positions_root_relative(s, m.frames.row(t));
    for (const auto& pr : pairs) {
      EXPECT_EQ(s.joint(pr[0]).side, Side::kRight);
      EXPECT_EQ(s.joint(pr[1]).side, Side::kLeft);
      EXPECT_LT(p[pr[0]].x(), p[pr[1]].x()) << s.joint(pr[0]).name << " frame " << t;
    }
  }
}

}  // namespace
}  // namespace erd::kinematics
