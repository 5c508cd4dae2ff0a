#include "erd/eval/mpjpe.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::eval {
namespace {

Frames rest(Index t) { return Frames(t, 99, 0.0f); }

TEST(Mpjpe, IsZeroForTheTruthAndIgnoresTheRoot) {
  Frames gt = rest(4);
  gt(1, 9) = -0.4f;  // a bent right knee
  Frames pred = gt;
  for (Index t = 0; t < 4; ++t) {
    for (Index d = 0; d < 6; ++d) pred(t, d) = 0.7f;  // root translation and rotation
  }
  for (double e : mpjpe_frame_errors(gt, pred)) EXPECT_EQ(e, 0.0);
}

// A knee rotation of theta about x moves the right foot, toe and toe end rigidly about the
// knee; each moves 2 |v| sin(theta / 2) (the axis is perpendicular to every v in the y-z
// plane), and the other 19 scored joints not at all.
TEST(Mpjpe, MatchesAHandComputedKneeBend) {
  const double theta = 0.5;
  const Frames gt = rest(2);
  Frames pred = rest(2);
  pred(1, 9) = static_cast<float>(theta);
  const double shank = 454.206447;
  const double foot = 162.767078;
  const double toe = 74.999437;
  const double chord = 2.0 * std::sin(static_cast<double>(static_cast<float>(theta)) / 2.0);
  const double expected = chord *
                          (shank + std::hypot(shank, foot) + std::hypot(shank, foot + toe)) /
                          22.0;
  const auto e = mpjpe_frame_errors(gt, pred);
  EXPECT_EQ(e[0], 0.0);
  EXPECT_NEAR(e[1], expected, 1e-3);  // the protocol's Rodrigues epsilon is below 1e-3 mm here
}

TEST(Mpjpe, ScoresOnlyTheTwentyTwoLiteratureJoints) {
  // Joint 20 (left thumb) sits at the wrist and joint 21 is its end: turning the thumb moves
  // only joint 21, which is scored; joint 5's triple moves nothing (its child list is empty).
  Frames pred = rest(1);
  pred(0, 3 * 5 + 3) = 1.0f;
  EXPECT_NEAR(mpjpe_frame_errors(rest(1), pred)[0], 0.0, 1e-12);
  pred = rest(1);
  pred(0, 3 * 20 + 3) = 1.0f;
  EXPECT_GT(mpjpe_frame_errors(rest(1), pred)[0], 1.0);
}

TEST(Mpjpe, RejectsMismatchedShapes) {
  EXPECT_THROW(mpjpe_frame_errors(rest(3), rest(2)), Error);
  EXPECT_THROW(mpjpe_frame_errors(Frames(2, 54, 0.0f), Frames(2, 54, 0.0f)), Error);
}

}  // namespace
}  // namespace erd::eval
