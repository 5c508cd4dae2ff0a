#include "erd/eval/mpjpe.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/kinematics/forward_kinematics.h"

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
  for (double e : mpjpe22_frame_errors(gt, pred)) EXPECT_EQ(e, 0.0);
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
  const double moved = chord * (shank + std::hypot(shank, foot) + std::hypot(shank, foot + toe));
  const auto e = mpjpe22_frame_errors(gt, pred);
  EXPECT_EQ(e[0], 0.0);
  EXPECT_NEAR(e[1], moved / 22.0, 1e-3);  // the protocol's Rodrigues epsilon is below 1e-3 mm here
  // The literature's form divides the same three moved joints by 32 (none of them is a twin).
  EXPECT_NEAR(mpjpe_frame_errors(gt, pred)[1], moved / 32.0, 1e-3);
}

// The literature's form counts a duplicated joint's error once more through its twin: the
// left hand (19) carries the thumb's base (20) with it, so an elbow bend that moves only the
// hand and what hangs on it counts the hand twice and the wrist end (22, twin of 23) twice.
TEST(Mpjpe, TheLiteratureFormCountsTheTwinsOfDuplicatedJoints) {
  const kinematics::Skeleton& skeleton = kinematics::h36m_skeleton();
  Frames pred = rest(1);
  pred(0, 3 * 18 + 3) = 0.7f;  // the left forearm's rotation moves joints 19-23
  const auto g = kinematics::joint_positions_root_relative(skeleton, rest(1).row(0));
  const auto p = kinematics::joint_positions_root_relative(skeleton, pred.row(0));
  double moved = 0.0;
  for (int j : {19, 19, 21, 22, 22}) moved += (g[j] - p[j]).norm();
  EXPECT_GT(moved, 10.0);
  EXPECT_NEAR(mpjpe_frame_errors(rest(1), pred)[0], moved / 32.0, 1e-9);
  // A prediction's own value at a fixed joint never counts: the truth's replaces it.
  auto shifted = p;
  shifted[1] += Eigen::Vector3d(50.0, 0.0, 0.0);
  EXPECT_NEAR(mpjpe_literature(g, shifted), moved / 32.0, 1e-9);
}

// The numpy statement of the papers' formula (tools/reference/mpjpe_literature.py) on seeded
// random poses from small to wild angles, to 1e-4 mm.
TEST(Mpjpe, MatchesTheNumpyStatementOfThePapersFormula) {
  std::ifstream in(std::string(ERD_SOURCE_DIR) + "/tests/fixtures/mpjpe_literature.txt");
  ASSERT_TRUE(in.good());
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  ASSERT_EQ(rows.size() % 3, 0u);
  ASSERT_GE(rows.size(), 30u);
  auto frame = [](const std::string& text) {
    Frames f(1, 99, 0.0f);
    std::istringstream values(text);
    for (Index d = 0; d < 99; ++d) values >> f(0, d);
    return f;
  };
  for (std::size_t i = 0; i < rows.size(); i += 3) {
    const double expected = std::stod(rows[i + 2]);
    EXPECT_NEAR(mpjpe_frame_errors(frame(rows[i]), frame(rows[i + 1]))[0], expected, 1e-4)
        << "pair " << i / 3;
  }
}

TEST(Mpjpe, TheTwentyTwoJointFormScoresOnlyThePredictedJoints) {
  // Joint 20 (left thumb) sits at the wrist and joint 21 is its end: turning the thumb moves
  // only joint 21, which is scored; joint 5's triple moves nothing (its child list is empty).
  Frames pred = rest(1);
  pred(0, 3 * 5 + 3) = 1.0f;
  EXPECT_NEAR(mpjpe22_frame_errors(rest(1), pred)[0], 0.0, 1e-12);
  pred = rest(1);
  pred(0, 3 * 20 + 3) = 1.0f;
  EXPECT_GT(mpjpe22_frame_errors(rest(1), pred)[0], 1.0);
}

TEST(Mpjpe, RejectsMismatchedShapes) {
  EXPECT_THROW(mpjpe_frame_errors(rest(3), rest(2)), Error);
  EXPECT_THROW(mpjpe_frame_errors(Frames(2, 54, 0.0f), Frames(2, 54, 0.0f)), Error);
  EXPECT_THROW(mpjpe22_frame_errors(rest(3), rest(2)), Error);
}

}  // namespace
}  // namespace erd::eval
