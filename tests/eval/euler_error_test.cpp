#include "erd/eval/euler_error.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/kinematics/skeleton.h"

namespace erd::eval {
namespace {

// A [T, 99] sequence where the right-knee x angle (dim 9) ramps and everything else is 0.
Frames knee_ramp(Index T, double slope, double offset = 0.0) {
  Frames f(T, kinematics::kH36mDims);
  for (Index t = 0; t < T; ++t)
    f(t, 9) = static_cast<float>(offset + slope * static_cast<double>(t));
  return f;
}

TEST(EulerError, IsZeroForAPerfectPrediction) {
  const Frames gt = knee_ramp(10, 0.01);
  for (double e : euler_frame_errors(gt, gt)) EXPECT_EQ(e, 0.0);
}

TEST(EulerError, IsTheAngleDifferenceOnTheComparedDims) {
  // A pure x rotation converts to (-theta, 0, 0), so the error is |theta_gt - theta_pred|.
  const Frames gt = knee_ramp(10, 0.01);
  const Frames pred = knee_ramp(10, 0.01, 0.2);
  for (double e : euler_frame_errors(gt, pred)) EXPECT_NEAR(e, 0.2, 1e-6);
}

TEST(EulerError, FiltersDimsOnTheGroundTruthNotThePrediction) {
  // The ground truth is constant in dim 9, so it is not compared; a prediction that moves
  // there scores 0. Filtering on the prediction would give the opposite.
  const Frames gt = knee_ramp(10, 0.0, 0.3);
  const Frames pred = knee_ramp(10, 0.05);
  for (double e : euler_frame_errors(gt, pred)) EXPECT_EQ(e, 0.0);
  // And a constant prediction against moving ground truth is scored in full.
  const auto e = euler_frame_errors(pred, gt);
  EXPECT_NEAR(e[9], std::abs(0.45 - 0.3), 1e-6);
}

TEST(EulerError, IgnoresTheRootDims) {
  Frames gt = knee_ramp(10, 0.01);
  Frames pred = gt;
  for (Index t = 0; t < 10; ++t) {
    for (Index d = 0; d < 6; ++d) {
      gt(t, d) = static_cast<float>(t);
      pred(t, d) = -5.0f;
    }
  }
  for (double e : euler_frame_errors(gt, pred)) EXPECT_EQ(e, 0.0);
}

TEST(EulerError, SplitsOverTheJointsTheSquaredErrorOfEachFrame) {
  // Joint 2 (the right knee, dims 9-11) off by 0.2 and joint 14 (the head, dims 45-47) by 0.1
  // in its x angle: their squared errors are 0.04 and 0.01, everything else 0, and e(t)^2 is
  // their sum.
  Frames moving = knee_ramp(10, 0.01);
  Frames shifted = knee_ramp(10, 0.01, 0.2);
  for (Index t = 0; t < 10; ++t) {
    moving(t, 45) = static_cast<float>(0.02 * static_cast<double>(t));
    shifted(t, 45) = moving(t, 45) + 0.1f;
  }
  const EulerErrors e = euler_errors(moving, shifted);
  ASSERT_EQ(e.joints, kinematics::kH36mJoints);
  ASSERT_EQ(kinematics::h36m_skeleton().joint(14).name, "Head");
  ASSERT_EQ(e.joint_sq.size(), 10u * 32u);
  for (Index t = 0; t < 10; ++t) {
    double sum = 0.0;
    for (Index j = 0; j < e.joints; ++j) {
      const double v = e.joint_sq[static_cast<std::size_t>(t * e.joints + j)];
      sum += v;
      if (j == 2) {
        EXPECT_NEAR(v, 0.04, 1e-6) << t;
      } else if (j == 14) {
        EXPECT_NEAR(v, 0.01, 1e-6) << t;
      } else {
        EXPECT_EQ(v, 0.0) << t << " " << j;
      }
    }
    EXPECT_NEAR(sum, e.frame[static_cast<std::size_t>(t)] * e.frame[static_cast<std::size_t>(t)],
                1e-12);
  }
  EXPECT_EQ(e.frame, euler_frame_errors(moving, shifted));
}

TEST(CumulativeError, OfAConstantErrorGrowsWithTheSquareRootOfTheHorizon) {
  // docs/spec/baselines.md 4.4 unit check: per-frame error e everywhere gives
  // CUM(h) = e sqrt(t(h)).
  const std::vector<double> e(100, 0.7);
  for (Index t : {1, 2, 4, 14, 100}) EXPECT_NEAR(cumulative_error(e, t), 0.7 * std::sqrt(t), 1e-12);
  EXPECT_THROW(cumulative_error(e, 0), Error);
  EXPECT_THROW(cumulative_error(e, 101), Error);
}

TEST(EulerError, RejectsMismatchedShapes) {
  EXPECT_THROW(euler_frame_errors(knee_ramp(10, 0.1), knee_ramp(9, 0.1)), Error);
  EXPECT_THROW(euler_frame_errors(Frames(3, 98), Frames(3, 98)), Error);
}

}  // namespace
}  // namespace erd::eval
