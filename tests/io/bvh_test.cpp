#include "erd/io/bvh.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "erd/data/h36m.h"
#include "erd/io/bvh_h36m.h"
#include "erd/io/bvh_motion.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/kinematics/rotation.h"

#include "tests/test_util.h"

namespace erd::io {
namespace {

using erd::testing::throws_error;

// A root with one joint and an End Site; the root turns 90 degrees about z in frame 2.
constexpr const char* kTwoJoints =
    "HIERARCHY\n"
    "ROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation "
    "Xrotation\n"
    "\tJOINT Upper Arm\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 2\nFrame Time: .0083333\n"
    "1 2 3 0 0 0 0 0 0\n"
    "0 0 0 90 0 0 0 0 0\n";

TEST(Bvh, ParsesTheHierarchyChannelsAndFrames) {
  const Bvh b = parse_bvh(kTwoJoints, "t.bvh");
  ASSERT_EQ(b.nodes.size(), 3u);
  EXPECT_EQ(b.nodes[1].name, "Upper Arm");  // the rest of the line: names may have spaces
  EXPECT_TRUE(b.nodes[2].end_site);
  EXPECT_EQ(b.channels, 9);
  EXPECT_EQ(b.frames, 2);
  EXPECT_DOUBLE_EQ(b.frame_time, 0.0083333);
  EXPECT_EQ(b.nodes[1].first_value, 6);
  // Frame 0: translated root; frame 1: the root's z rotation swings the arm from +y to -x.
  auto p = bvh_positions(b, 0);
  EXPECT_LT((p[2] - Eigen::Vector3d(1, 17, 3)).norm(), 1e-12);
  p = bvh_positions(b, 1);
  EXPECT_LT((p[1] - Eigen::Vector3d(-10, 0, 0)).norm(), 1e-12);
  EXPECT_LT((p[2] - Eigen::Vector3d(-15, 0, 0)).norm(), 1e-12);
}

TEST(Bvh, AcceptsRealWorldQuirks) {
  // BOM, CRLF, lower-case keywords, a named End Site, a frame wrapped over two lines.
  std::string text =
      "\xEF\xBB\xBFhierarchy\r\nroot A\r\n{\r\noffset 0 0 0\r\nchannels 3 xrotation yrotation "
      "zrotation\r\n"
      "End Site tip\r\n{\r\nOFFSET 1 0 0\r\n}\r\n}\r\nmotion\r\nframes: 1\r\nframe time: 0.04\r\n0 "
      "0\r\n90\r\n";
  const Bvh b = parse_bvh(text, "q.bvh");
  EXPECT_EQ(b.frames, 1);
  EXPECT_LT((bvh_positions(b, 0)[1] - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(Bvh, MalformedFilesGiveTheLineAndWhatWasExpected) {
  auto rejects = [](const std::string& text, std::string_view part) {
    return throws_error([&] { parse_bvh(text, "w.bvh"); }, ErrorKind::kParse, part);
  };
  std::string short_frame = kTwoJoints;
  short_frame.resize(short_frame.size() - 8);  // the last frame loses 4 values
  EXPECT_TRUE(rejects(short_frame,
                      "w.bvh:20: expected 9 values for frame 2 of 2, got 5 (the file ends early)"));
  std::string bad_channel = kTwoJoints;
  bad_channel.replace(bad_channel.find("Yrotation\n\t\tEnd"), 9, "Wrotation");
  EXPECT_TRUE(rejects(bad_channel,
                      "w.bvh:9: expected a channel name (Xposition ... Zrotation), got Wrotation"));
  std::string repeated = kTwoJoints;
  repeated.replace(repeated.find("Zrotation Xrotation Yrotation"), 29,
                   "Zrotation Zrotation Yrotation");
  EXPECT_TRUE(rejects(repeated, "channel Zrotation repeated in joint Upper Arm"));
  std::string nan = kTwoJoints;
  nan.replace(nan.rfind("90"), 2, "nan");
  EXPECT_TRUE(rejects(nan, "w.bvh:20: expected a channel value, got \"nan\""));
  EXPECT_TRUE(rejects(std::string(kTwoJoints).replace(0, 9, "HIERACHY"),
                      "w.bvh:1: expected HIERARCHY, got HIERACHY"));
  std::string second_root = kTwoJoints;
  second_root.replace(second_root.find("MOTION"), 6, "ROOT B\n{\nOFFSET 0 0 0\n}\nMOTION");
  EXPECT_TRUE(rejects(second_root, "a second ROOT"));
  EXPECT_TRUE(rejects("HIERARCHY\nROOT A\n{\nOFFSET 0 0\n",
                      "expected an OFFSET value, got the end of the file"));
}

TEST(Bvh, SurvivesAdversarialInput) {
  auto rejects = [](const std::string& text, std::string_view part) {
    return throws_error([&] { parse_bvh(text, "w.bvh"); }, ErrorKind::kParse, part);
  };
  // A hierarchy 10,000 joints deep parses without recursion, and its positions are computed.
  const int depth = 10000;
  std::string deep = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n";
  for (int k = 1; k < depth; ++k) deep += "JOINT J" + std::to_string(k) + "\n{\nOFFSET 0 1 0\n";
  for (int k = 1; k < depth; ++k) deep += "}\n";
  deep += "}\nMOTION\nFrames: 1\nFrame Time: 0.04\n90\n";
  const Bvh b = parse_bvh(deep, "deep.bvh");
  ASSERT_EQ(b.nodes.size(), static_cast<std::size_t>(depth));
  const auto p = bvh_positions(b, 0);
  EXPECT_LT((p.back() - Eigen::Vector3d(-(depth - 1), 0, 0)).norm(), 1e-6);
  // A million channels on one joint, a NUL byte, and a file that ends inside the hierarchy
  // or in the middle of a frame.
  std::string many = kTwoJoints;
  many.replace(many.find("CHANNELS 3"), 10, "CHANNELS 1000000");
  EXPECT_TRUE(rejects(many, "w.bvh:9: expected a channel count from 0 to 6"));
  std::string nul = kTwoJoints;
  nul[nul.find("OFFSET 0 10 0") + 7] = '\0';
  EXPECT_TRUE(rejects(nul, "w.bvh:8:"));
  const std::string two = kTwoJoints;
  EXPECT_TRUE(rejects(two.substr(0, two.find("\t\tEnd Site")), "got the end of the file"));
  std::string mid = kTwoJoints;
  mid.resize(mid.size() - 3);
  EXPECT_TRUE(rejects(mid, "w.bvh:20: expected 9 values for frame 2 of 2"));
  // A frame count far beyond the values present is refused without allocating for it.
  std::string huge = kTwoJoints;
  huge.replace(huge.find("Frames: 2"), 9, "Frames: 100000000000000");
  EXPECT_TRUE(rejects(huge, "w.bvh:"));
}

TEST(Bvh, WritesBackAnyFiniteValueItReads) {
  // Found by fuzz_bvh: an offset of 3.3e57 was read but the writer's buffer refused it.
  const auto fixture =
      std::filesystem::path(ERD_SOURCE_DIR) / "tests/fixtures/fuzz/bvh_huge_value.bvh";
  const Bvh b = read_bvh(fixture);
  const Bvh again = parse_bvh(format_bvh(b), "again.bvh");
  EXPECT_EQ(again.nodes[1].offset.x(), b.nodes[1].offset.x());
  EXPECT_GT(b.nodes[1].offset.x(), 3e57);
  // Found by fuzz_bvh: a frame time of 8.3e-25 s was read, then written as 0.0000000.
  const Bvh tiny = read_bvh(std::filesystem::path(ERD_SOURCE_DIR) /
                            "tests/fixtures/fuzz/bvh_tiny_frame_time.bvh");
  EXPECT_TRUE(throws_error([&] { format_bvh(tiny); }, ErrorKind::kInvalidArgument,
                           "below the 1e-6 s the writer's 7 decimals can express"));
  // Found by fuzz_bvh under UBSan: a 74-digit frame count was cast to an integer before the
  // check against the file size.
  EXPECT_TRUE(throws_error(
      [] {
        read_bvh(std::filesystem::path(ERD_SOURCE_DIR) /
                 "tests/fixtures/fuzz/bvh_huge_frame_count.bvh");
      },
      ErrorKind::kParse, "cannot fit in a file of"));
}

TEST(Bvh, WritesWhatItReadsAndRejectsBadNames) {
  Bvh b = parse_bvh(kTwoJoints, "t.bvh");
  EXPECT_TRUE(throws_error([&] { format_bvh(b); }, ErrorKind::kInvalidArgument, "\"Upper Arm\""));
  b.nodes[1].name = "UpperArm";
  const std::string text = format_bvh(b);
  EXPECT_NE(text.find("ROOT Hips\n{\n\tOFFSET 0.000000 0.000000 0.000000\n"), std::string::npos)
      << text;
  EXPECT_NE(
      text.find(
          "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0.000000 5.000000 0.000000\n\t\t}\n\t}\n}\nMOTION\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("Frame Time: 0.0083333\n"), std::string::npos);
  const Bvh again = parse_bvh(text, "again.bvh");
  EXPECT_EQ(again.values, b.values);
  EXPECT_EQ(format_bvh(again), text);
}

TEST(Bvh, ReadsTheCmuAndBoxingFilesOfAssimpTestmodels) {
  const std::filesystem::path dir = "/usr/share/assimp/models/BVH";
  if (!std::filesystem::exists(dir / "01_01.bvh"))
    GTEST_SKIP() << "assimp-testmodels not installed";
  const Bvh cmu = read_bvh(dir / "01_01.bvh");
  EXPECT_EQ(cmu.nodes.size(), 38u);  // ROOT + 30 JOINTs + 7 End Sites
  EXPECT_EQ(cmu.channels, 96);
  EXPECT_EQ(cmu.frames, 2752);
  EXPECT_DOUBLE_EQ(cmu.frame_time, 0.0083333);
  EXPECT_TRUE(cmu.warnings.empty());
  // Y up and facing +z: the left leg is at +x, the head above the hips.
  const auto p = bvh_positions(cmu, 100);
  const auto find = [&](const std::string& name) {
    for (std::size_t i = 0; i < cmu.nodes.size(); ++i) {
      if (cmu.nodes[i].name == name) return i;
    }
    return std::size_t{0};
  };
  EXPECT_GT(p[find("Head")].y(), p[find("Hips")].y());
  const Bvh boxing = read_bvh(dir / "Boxing_Toes.bvh");
  EXPECT_EQ(boxing.frames, 3069);
  EXPECT_EQ(boxing.channels, 66);
  ASSERT_EQ(boxing.warnings.size(), 1u);  // its 3070th frame line
  EXPECT_NE(boxing.warnings[0].find("values after the last frame ignored"), std::string::npos);
}

TEST(H36mBvh, RoundTripsToTheSameJointPositionsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  const data::H36mDataset d(dir);
  const Frames raw = d.load({5, "walking", 1}).frames.slice_rows(0, 400);
  const Bvh bvh = parse_bvh(format_bvh(h36m_to_bvh(raw, {50.0, false, 1.0})), "walk.bvh");
  EXPECT_EQ(bvh.channels, 78);
  EXPECT_EQ(bvh.nodes.size(), 32u);
  EXPECT_DOUBLE_EQ(bvh.frame_time, 0.02);
  const Frames ref = kinematics::global_joint_positions(kinematics::h36m_skeleton(), raw);
  double worst = 0.0;
  for (Index t = 0; t < raw.rows(); t += 7) {
    const auto p = bvh_positions(bvh, t);
    for (Index j = 0; j < 32; ++j) {
      worst = std::max(
          worst,
          (p[j] - Eigen::Vector3d(ref(t, 3 * j), ref(t, 3 * j + 1), ref(t, 3 * j + 2))).norm());
    }
  }
  EXPECT_LT(worst, 1e-3) << "mm";  // docs/spec/formats.md 3.10: <= 1e-3 mm with %.6f
  // No frame-to-frame jump above 180 degrees in any channel (continuity, 3.4 step 5).
  for (Index t = 1; t < bvh.frames; ++t) {
    for (Index k = 3; k < bvh.channels; ++k)
      EXPECT_LT(std::abs(bvh.value(t, k) - bvh.value(t - 1, k)), 180.0) << t << " " << k;
  }
}

TEST(H36mBvh, LiftPutsTheLowestJointOnTheFloor) {
  Frames f(3, 99);
  for (Index t = 0; t < 3; ++t) f(t, 1) = 1.0f;  // rises 1 mm a frame
  const Bvh b = h36m_to_bvh(f, {});
  double lowest = 1e9;
  for (Index t = 0; t < b.frames; ++t) {
    for (const auto& p : bvh_positions(b, t)) lowest = std::min(lowest, p.y());
  }
  EXPECT_NEAR(lowest, 0.0, 1e-4);  // the lift is computed from float positions
}

}  // namespace
}  // namespace erd::io

namespace erd::io {
namespace {

TEST(BvhImport, RecoversTheHuman36mFrameFromItsBvhOnRealData) {
  ERD_REQUIRE_DATA(dir);
  const data::H36mDataset d(dir);
  const Frames raw = d.load({5, "walking", 1}).frames.slice_rows(0, 300);
  const Bvh bvh = parse_bvh(format_bvh(h36m_to_bvh(raw, {50.0, false, 1.0})), "walk.bvh");
  const BvhMotion m = bvh_to_motion(bvh, {});
  ASSERT_EQ(m.frames.cols(), 99);
  ASSERT_EQ(m.frames.rows(), 300);
  EXPECT_EQ(m.fps, 50.0);
  double worst_root = 0.0, worst_rot = 0.0;
  for (Index t = 0; t < raw.rows(); ++t) {
    for (Index k = 0; k < 6 && t > 0; ++k)
      worst_root = std::max(worst_root, std::abs(double(m.frames(t, k) - raw(t, k))));
    for (Index j = 1; j < 32; ++j) {
      const Index c = 3 * j + 3;
      const auto R = kinematics::expmap_to_rotmat({raw(t, c), raw(t, c + 1), raw(t, c + 2)});
      const auto S =
          kinematics::expmap_to_rotmat({m.frames(t, c), m.frames(t, c + 1), m.frames(t, c + 2)});
      worst_rot = std::max(worst_rot, (R - S).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_root, 1e-4);  // docs/spec/formats.md 3.10: 1.0e-5 measured with %.6f
  EXPECT_LT(worst_rot, 1e-6);
}

TEST(BvhImport, CmuFileResampledTo25FpsExportsBackToTheSamePoses) {
  const std::filesystem::path file = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "assimp-testmodels not installed";
  const Bvh cmu = read_bvh(file);
  const BvhMotion m = bvh_to_motion(cmu, {25.0, 1.0});
  EXPECT_EQ(m.fps, 25.0);
  EXPECT_EQ(m.frames.rows(), (cmu.frames - 1) * 25 / 120 + 1);
  EXPECT_EQ(m.skeleton.size(), 38);
  EXPECT_EQ(m.skeleton.joint(m.skeleton.find("LeftUpLeg").value()).side, kinematics::Side::kLeft);
  const Bvh back =
      parse_bvh(format_bvh(motion_to_bvh(m.skeleton, m.frames, {25.0, false, 1.0})), "back.bvh");
  // Frame 5k at 25 fps is frame 24k at 120 fps: no interpolation there, so poses must agree,
  // up to where the original root sits (the root trajectory is re-integrated from frame 0).
  for (Index k : {0, 5, 50, 100}) {
    const auto a = bvh_positions(cmu, 24 * k / 5);
    const auto b = bvh_positions(back, k);
    const Eigen::Vector3d shift = a[0] - b[0];
    for (std::size_t j = 0; j < a.size(); ++j)
      EXPECT_LT((a[j] - b[j] - shift).norm(), 1e-3) << k << " " << j;
  }
}

}  // namespace
}  // namespace erd::io

namespace erd::io {
namespace {

// A 25 fps stream kept from 50 fps data carries every other raw increment: root_steps 2
// makes the exported body travel twice as far, at its true speed; rotations are unchanged.
TEST(BvhExport, RootStepsScaleTheIntegratedTrajectory) {
  Frames f(5, 99, 0.0f);
  for (Index t = 0; t < 5; ++t) {
    f(t, 0) = 10.0f;  // 10 mm along x per raw step
    f(t, 9) = -0.3f;  // a bent right knee
  }
  const Bvh one = h36m_to_bvh(f, {25.0, false, 1.0, 1.0});
  const Bvh two = h36m_to_bvh(f, {25.0, false, 1.0, 2.0});
  const Index last = (one.frames - 1) * one.channels;
  EXPECT_NEAR(two.values[last] - two.values[0], 2.0 * (one.values[last] - one.values[0]), 1e-9);
  EXPECT_GT(one.values[last] - one.values[0], 30.0);
  for (Index c = 6; c < one.channels; ++c)
    EXPECT_DOUBLE_EQ(one.values[last + c], two.values[last + c]);
}

}  // namespace
}  // namespace erd::io
