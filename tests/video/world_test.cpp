// Bone scales and furniture of video/world.h on synthetic motion with known answers.
#include "erd/video/world.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "erd/kinematics/skeleton.h"

namespace erd::video {
namespace {

TEST(BoneScales, StayWithinTheirSpreadAndKeepLeftLikeRight) {
  const std::array<double, 32> s = bone_scales(3, 5, 0.08);
  EXPECT_EQ(s[0], 1.0);
  double lo = 2, hi = 0;
  for (std::size_t j = 1; j < 32; ++j) {
    EXPECT_GE(s[j], 0.92);
    EXPECT_LE(s[j], 1.08);
    lo = std::min(lo, s[j]);
    hi = std::max(hi, s[j]);
  }
  EXPECT_GT(hi - lo, 0.01);  // proportions vary, not just the size
  for (std::size_t r = 1; r <= 5; ++r) EXPECT_EQ(s[r], s[r + 5]);    // legs
  for (std::size_t l = 16; l <= 23; ++l) EXPECT_EQ(s[l], s[l + 8]);  // arms
  EXPECT_EQ(bone_scales(3, 5, 0.08), s);  // a pure function of (seed, subject)
  EXPECT_NE(bone_scales(3, 6, 0.08), s);  // another subject, another body
  EXPECT_NE(bone_scales(4, 5, 0.08), s);
  for (const double v : bone_scales(3, 5, 0.0)) EXPECT_EQ(v, 1.0);
  EXPECT_THROW(bone_scales(3, 5, 0.6), Error);
}

TEST(BoneScales, ScaleEveryBoneAndKeepTheFeetOnTheFloor) {
  Frames still(20, 99, 0.0f);
  const WorldMotion plain = place_in_world(still, 1);
  const std::array<double, 32> s = bone_scales(1, 9, 0.08);
  const WorldMotion scaled = place_in_world(still, 1, 40.0, s);
  const auto& skeleton = kinematics::h36m_skeleton();
  for (Index j = 1; j < 32; ++j) {
    const auto k = static_cast<std::size_t>(j),
               parent = static_cast<std::size_t>(skeleton.joint(j).parent);
    const double before = (plain.joints[0][k] - plain.joints[0][parent]).norm();
    const double after = (scaled.joints[0][k] - scaled.joints[0][parent]).norm();
    EXPECT_NEAR(after, s[k] * before, 1e-6) << j;
  }
  const auto lowest = [](const std::vector<Eigen::Vector3d>& p) {
    double z = 1e9;
    for (Index j : {3, 4, 5, 8, 9, 10}) z = std::min(z, p[static_cast<std::size_t>(j)].z());
    return z;
  };
  EXPECT_NEAR(lowest(scaled.joints[0]), 40.0, 1e-6);
  EXPECT_NEAR(lowest(plain.joints[0]), 40.0, 1e-6);
  EXPECT_NE(scaled.joints[0][15].z(), plain.joints[0][15].z());  // a taller or shorter body
}

// A pose on a chair: pelvis 650 mm up, thighs forward along +x, shins down, feet flat, spine
// up. Standing: the same with the legs straight down.
std::vector<Eigen::Vector3d> pose(bool sitting, double lean = 0.0) {
  std::vector<Eigen::Vector3d> p(32, Eigen::Vector3d::Zero());
  const double z = sitting ? 650.0 : 940.0;
  p[0] = {0, 0, z};
  for (const auto& [hip, y] : {std::pair<std::size_t, double>{1, -130.0}, {6, 130.0}}) {
    p[hip] = {0, y, z};
    p[hip + 1] = sitting ? Eigen::Vector3d(440, y, z - 20) : Eigen::Vector3d(0, y, z - 440);
    p[hip + 2] = p[hip + 1] - Eigen::Vector3d(0, 0, sitting ? 520 : 450);
    p[hip + 3] = p[hip + 2] + Eigen::Vector3d(150, 0, -50);
    p[hip + 4] = p[hip + 3] + Eigen::Vector3d(70, 0, 0);
  }
  for (std::size_t j = 11; j < 32; ++j) p[j] = {lean, 0.0, z + 30.0 * static_cast<double>(j - 10)};
  return p;
}

TEST(Furniture, ASeatedActorGetsASeatUnderThePelvisAndAStandingOneNone) {
  std::vector<std::vector<Eigen::Vector3d>> sits(300, pose(true));
  const std::vector<Solid> room = furniture_for(sits, 1, "S1/sitting_1");
  ASSERT_FALSE(room.empty());
  // The first solid is the seat: under the pelvis, its top below the hips by about 60 mm.
  const Solid& seat = room.front();
  EXPECT_TRUE(seat.contains({0, 0, seat.centre.z()}));
  EXPECT_NEAR(seat.centre.z() + seat.half.z(), 650.0 - 60.0, 1e-6);
  for (const Solid& s : room)
    for (Index j : {0, 2, 3, 4, 5, 7, 8, 9, 10, 13, 15})
      EXPECT_FALSE(s.contains(sits[0][static_cast<std::size_t>(j)]));
  EXPECT_EQ(furniture_for(sits, 1, "S1/sitting_1").size(), room.size());  // pure
  // Another seed may pick a stool instead of a chair, or add a table.
  bool other = false;
  for (std::uint64_t seed = 2; seed < 12 && !other; ++seed)
    other = furniture_for(sits, seed, "S1/sitting_1").size() != room.size();
  EXPECT_TRUE(other);
  // Standing, or sitting for under 2 s, gets none.
  EXPECT_TRUE(
      furniture_for(std::vector<std::vector<Eigen::Vector3d>>(300, pose(false)), 1, "S1/walking_1")
          .empty());
  std::vector<std::vector<Eigen::Vector3d>> brief(300, pose(false));
  std::fill(brief.begin(), brief.begin() + 80, pose(true));
  EXPECT_TRUE(furniture_for(brief, 1, "S1/sitting_1").empty());
  // An actor who later stands where the seat would be, the knees (570 mm up) inside it, gets none.
  std::vector<std::vector<Eigen::Vector3d>> through(sits);
  for (std::size_t t = 200; t < 300; ++t) {
    through[t] = pose(false);
    for (auto& q : through[t]) q.z() += 70.0;
  }
  EXPECT_TRUE(furniture_for(through, 1, "S1/sitting_1").empty());
}

}  // namespace
}  // namespace erd::video
