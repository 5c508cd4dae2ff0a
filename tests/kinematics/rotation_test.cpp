#include "erd/kinematics/rotation.h"

#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace erd::kinematics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr EulerOrder kOrders[] = {EulerOrder::kXyz, EulerOrder::kXzy, EulerOrder::kYxz,
                                  EulerOrder::kYzx, EulerOrder::kZxy, EulerOrder::kZyx};

Eigen::Matrix3d angle_axis(const Eigen::Vector3d& r) {
  const double t = r.norm();
  if (t == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(t, r / t).toRotationMatrix();
}

// Random rotation vectors with angles spread over [0, pi], plus the awkward ones.
std::vector<Eigen::Vector3d> test_vectors() {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d axis(u(gen), u(gen), u(gen));
    axis.normalize();
    out.push_back(axis * kPi * (u(gen) + 1.0) / 2.0);
  }
  for (double t : {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1.0001e-4, 0.5, kPi - 1e-3, kPi - 1e-7, kPi}) {
    out.push_back(Eigen::Vector3d(0.6, -0.0, 0.8) * t);
    out.push_back(Eigen::Vector3d(0.0, 0.0, -1.0) * t);
  }
  return out;
}

TEST(ExpMap, MatchesEigenAngleAxis) {
  for (const auto& r : test_vectors()) {
    EXPECT_LT((expmap_to_rotmat(r) - angle_axis(r)).cwiseAbs().maxCoeff(), 1e-14) << r.transpose();
  }
}

TEST(ExpMap, RoundTripsThroughRotationMatrixAndQuaternion) {
  for (const auto& r : test_vectors()) {
    const Eigen::Vector3d back = rotmat_to_expmap(expmap_to_rotmat(r));
    // At exactly pi, r and -r are the same rotation; compare rotations there.
    EXPECT_LT((expmap_to_rotmat(back) - expmap_to_rotmat(r)).cwiseAbs().maxCoeff(), 1e-12)
        << r.transpose();
    if (r.norm() < kPi - 1e-6) {
      EXPECT_LT((back - r).norm(), 1e-9) << r.transpose();
      EXPECT_LT((quat_to_expmap(expmap_to_quat(r)) - r).norm(), 1e-12) << r.transpose();
    }
  }
}

TEST(ExpMap, TinyAnglesKeepFullRelativePrecision) {
  const Eigen::Vector3d r(1e-10, -2e-10, 3e-10);
  const Eigen::Vector3d back = rotmat_to_expmap(expmap_to_rotmat(r));
  EXPECT_LT((back - r).norm() / r.norm(), 1e-6);
}

TEST(EulerAngles, ComposeInTheNamedOrder) {
  const Eigen::Vector3d e(0.3, -0.7, 1.9);
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(1.9, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((euler_to_rotmat(e, EulerOrder::kZyx) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(EulerAngles, RoundTripInEveryOrderIncludingGimbalLock) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> outer(-kPi + 1e-6, kPi);
  std::uniform_real_distribution<double> middle(-kPi / 2 + 1e-6, kPi / 2 - 1e-6);
  for (EulerOrder order : kOrders) {
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d e(outer(gen), middle(gen), outer(gen));
      const Eigen::Vector3d back = rotmat_to_euler(euler_to_rotmat(e, order), order);
      EXPECT_LT((back - e).norm(), 1e-8) << euler_order_name(order) << " " << e.transpose();
    }
    // At gimbal lock only the rotation is defined, not the split between outer angles.
    for (double b : {kPi / 2, -kPi / 2, kPi / 2 - 1e-9}) {
      const Eigen::Matrix3d R = euler_to_rotmat(Eigen::Vector3d(0.4, b, -1.1), order);
      const Eigen::Matrix3d R2 = euler_to_rotmat(rotmat_to_euler(R, order), order);
      EXPECT_LT((R2 - R).cwiseAbs().maxCoeff(), 1e-8) << euler_order_name(order) << " b=" << b;
    }
  }
}

// docs/spec/protocol.md 4.7, to 1e-9.
struct ProtocolVector {
  Eigen::Vector3d r;
  double R[3][3];
  Eigen::Vector3d euler;
};

TEST(ProtocolConversions, ReproduceThePublishedTestVectors) {
  const ProtocolVector cases[] = {
      {{0, 0, 0}, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}},
      {{0.3896204, -0.0793586, -0.0356953},
       {{0.9962640476844007, 0.019499038663316516, -0.08412927318866666},
        {-0.05001027011031745, 0.9244720961265975, -0.37795543761117373},
        {0.07040539751709317, 0.3807507418608232, 0.9219934646783334}},
       {-0.389039770, 0.084228831, 0.019569661}},
      {{-0.3754151, 0, 0},
       {{1, 0, 0},
        {0, 0.9303555462526986, 0.366658634804204},
        {0, -0.366658634804204, 0.9303555462526986}},
       {0.375414975, 0, 0}},
      {{1, 2, 3},
       {{-0.6949204496409018, 0.7135209594872696, 0.0892928435554542},
        {-0.19200697498237662, -0.3037849612622321, 0.933192299168947},
        {0.6929781332018851, 0.6313496543457315, 0.34810751936888384}},
       {1.213755030, -0.089411930, 2.342988809}},
      {{0, kPi / 2, 0},
       {{1.517819644414331e-07, 0, 0.999999924109015},
        {0, 1, 0},
        {-0.999999924109015, 0, 1.517819644414331e-07}},
       {0, -1.570406735, 0}},
  };
  for (const auto& c : cases) {
    const Eigen::Matrix3d R = expmap_to_rotmat_protocol(c.r);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(R(i, j), c.R[i][j], 1e-9) << c.r.transpose() << " R" << i << j;
    }
    // Euler values are given to 9 decimals.
    EXPECT_LT((rotmat_to_euler_protocol(R) - c.euler).cwiseAbs().maxCoeff(), 1e-9)
        << c.r.transpose();
  }
}

TEST(ProtocolConversions, EulerSatisfiesTheTransposedZyxCharacterisation) {
  // R^T = Rz(E3) Ry(E2) Rx(E1) for orthonormal R (docs/spec/protocol.md 4.3).
  for (const auto& r : test_vectors()) {
    if (r.norm() > kPi - 1e-3) continue;
    const Eigen::Matrix3d R = expmap_to_rotmat(r);
    const Eigen::Vector3d e = rotmat_to_euler_protocol(R);
    const Eigen::Matrix3d rebuilt =
        euler_to_rotmat(Eigen::Vector3d(e[2], e[1], e[0]), EulerOrder::kZyx);
    EXPECT_LT((rebuilt - R.transpose()).cwiseAbs().maxCoeff(), 1e-9) << r.transpose();
  }
}

TEST(ProtocolConversions, PureXRotationGivesNegatedFirstAngle) {
  const Eigen::Vector3d e = rotmat_to_euler_protocol(expmap_to_rotmat_protocol({-0.8, 0, 0}));
  EXPECT_NEAR(e[0], 0.8, 1e-6);
  EXPECT_EQ(e[1], 0.0);
  EXPECT_EQ(e[2], 0.0);
}

TEST(ProtocolConversions, GimbalBranchFiresOnExactUnitEntry) {
  Eigen::Matrix3d R;
  R << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // R(0,2) == 1 exactly
  const Eigen::Vector3d e = rotmat_to_euler_protocol(R);
  EXPECT_DOUBLE_EQ(e[1], -kPi / 2);
  EXPECT_DOUBLE_EQ(e[2], 0.0);
  EXPECT_DOUBLE_EQ(e[0], std::atan2(0.0, 1.0));
}

}  // namespace
}  // namespace erd::kinematics
