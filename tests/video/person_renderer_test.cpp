#include "erd/video/person_renderer.h"

#include <cmath>
#include <cstring>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "erd/data/h36m.h"
#include "erd/video/targets.h"
#include "erd/video/world.h"

#include "tests/test_util.h"

namespace erd::video {
namespace {

// A standing pose: the Human3.6M rest pose, placed in the world (no exp maps needed).
std::vector<Eigen::Vector3d> rest_pose() {
  Frames still(3, 99, 0.0f);
  return place_in_world(still, 1).joints[0];
}

struct Shot {
  std::vector<Eigen::Vector2d> joints;
  PersonBox box, window;
  Camera crop;
};

Shot shoot(const std::vector<Eigen::Vector3d>& pose, const Camera& cam, Index size) {
  Shot s;
  for (Index j : kVideoJoints) s.joints.push_back(cam.project(pose[static_cast<std::size_t>(j)]));
  s.box = person_box(s.joints);
  s.window = crop_of(s.box);
  s.crop = cam.crop(s.window.x0, s.window.y0, s.window.side, size);
  return s;
}

TEST(PersonRenderer, IsAFunctionOfItsInputsAndTheSeed) {
  const auto pose = rest_pose();
  const Camera cam = h36m_camera(5, 1);
  const Shot s = shoot(pose, cam, 64);
  const Look a = look_for(7, "S5/walking_1", 1);
  const RenderedCrop r1 = render_person(pose, s.crop, a, frame_noise_seed(a, 10));
  const RenderedCrop r2 = render_person(pose, s.crop, a, frame_noise_seed(a, 10));
  EXPECT_EQ(r1.image.pixels(), r2.image.pixels());
  const RenderedCrop other_frame = render_person(pose, s.crop, a, frame_noise_seed(a, 11));
  EXPECT_NE(r1.image.pixels(), other_frame.image.pixels());  // fresh sensor noise per frame
  const Look b = look_for(8, "S5/walking_1", 1);
  EXPECT_NE(a.top.colour, b.top.colour);
  // The same person in every camera; only the room and the noise change with the camera.
  EXPECT_EQ(look_for(7, "S5/walking_1", 2).top.colour, a.top.colour);
}

TEST(PersonRenderer, TheBodyCoversItsJointsAndLeftLooksLikeRight) {
  const auto pose = rest_pose();
  const Camera cam = h36m_camera(5, 3);
  const Shot s = shoot(pose, cam, 96);
  const Look look = look_for(3, "S5/walking_1", 3);
  const RenderedCrop r = render_person(pose, s.crop, look, frame_noise_seed(look, 0));
  // The neck and the head are on the body, at a depth near their own, and visible.
  for (Index j : {13, 15}) {
    const Eigen::Vector2d p = s.crop.project(pose[static_cast<std::size_t>(j)]);
    const auto i = static_cast<std::size_t>(std::floor(p.y()) * 96 + std::floor(p.x()));
    EXPECT_LT(std::abs(r.depth[i] - s.crop.to_camera(pose[static_cast<std::size_t>(j)]).z()), 260.0)
        << "joint " << j;
    EXPECT_TRUE(joint_visible(r.depth, 96, p,
                              s.crop.to_camera(pose[static_cast<std::size_t>(j)]).z(), j,
                              look.radius_scale * look.torso_width));
  }
  // Background in a corner of the crop.
  EXPECT_TRUE(std::isinf(r.depth[0]));
  // Every right-side capsule has a left twin with the same radius and garment.
  const std::vector<Capsule> c = body_capsules(pose, look);
  ASSERT_EQ(c.size(), 20u);
  for (std::size_t k = 0; k < 4; ++k) {  // legs: right 0-3, left 4-7
    EXPECT_EQ(c[k].radius, c[k + 4].radius);
    EXPECT_EQ(c[k].garment, c[k + 4].garment);
  }
  for (std::size_t k = 14; k < 17; ++k) {  // arms: left 14-16, right 17-19
    EXPECT_EQ(c[k].radius, c[k + 3].radius);
    EXPECT_EQ(c[k].garment, c[k + 3].garment);
    EXPECT_NEAR((c[k].b - c[k].a).norm(), (c[k + 3].b - c[k + 3].a).norm(), k == 16 ? 1e-9 : 1e3);
  }
}

// FNV-1a over the crop's bytes and the depth's bits: a golden value pins a rendering down to
// the bit (docs/spec/video_rendering.md 2).
std::uint64_t checksum(const RenderedCrop& r) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto eat = [&h](std::uint8_t byte) { h = (h ^ byte) * 0x100000001b3ULL; };
  for (const io::Rgb& p : r.image.pixels()) {
    eat(p.r);
    eat(p.g);
    eat(p.b);
  }
  for (const double d : r.depth) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    for (int k = 0; k < 8; ++k) eat(static_cast<std::uint8_t>(bits >> (8 * k)));
  }
  return h;
}

// The values were taken before the rendering options of RenderOptions existed: without them
// the crops stay bit for bit what the shipped models were trained and scored on.
TEST(PersonRenderer, TheDefaultRenderingIsUnchanged) {
  const auto pose = rest_pose();
  const Look a = look_for(7, "S5/walking_1", 1);
  const RenderedCrop r1 =
      render_person(pose, shoot(pose, h36m_camera(5, 1), 64).crop, a, frame_noise_seed(a, 10));
  const Look b = look_for(3, "S9/sitting_2", 4);
  const RenderedCrop r2 =
      render_person(pose, shoot(pose, h36m_camera(9, 4), 96).crop, b, frame_noise_seed(b, 0));
  EXPECT_EQ(checksum(r1), 0x34d5bfd5ee940ea3ULL);
  EXPECT_EQ(checksum(r2), 0xee95f2df20d8ddacULL);
  // An empty scene, and blur asked for with one sample, are the plain rendering.
  const std::vector<Eigen::Vector3d> before = pose;
  EXPECT_EQ(checksum(render_person(pose, shoot(pose, h36m_camera(5, 1), 64).crop, a,
                                   frame_noise_seed(a, 10), {{}, &before, 1})),
            0x34d5bfd5ee940ea3ULL);
}

// A solid between the camera and a knee hides it: the depth buffer holds the solid's depth and
// the knee reads as occluded; the same solid behind the body changes nothing there.
TEST(PersonRenderer, ASolidInFrontOfTheKneeHidesIt) {
  const auto pose = rest_pose();
  const Camera cam = h36m_camera(5, 2);
  const Shot s = shoot(pose, cam, 48);
  const Look look = look_for(2, "S5/sitting_1", 2);
  const Eigen::Vector3d knee = pose[2];
  const Eigen::Vector3d towards = (cam.center - knee).normalized();
  const Eigen::Vector2d px = s.crop.project(knee);
  const auto i = static_cast<std::size_t>(std::floor(px.y()) * 48 + std::floor(px.x()));
  const double knee_depth = s.crop.to_camera(knee).z();
  const RenderedCrop plain = render_person(pose, s.crop, look, 1);
  EXPECT_TRUE(joint_visible(plain.depth, 48, px, knee_depth, 2));
  for (const Solid::Shape shape : {Solid::Shape::kBox, Solid::Shape::kCylinder}) {
    const Solid front{shape, knee + 400.0 * towards, {120, 120, 150}, 0.3, {0.5, 0.3, 0.1}};
    const RenderedCrop hidden =
        render_person(pose, s.crop, look, 1, {std::span<const Solid>(&front, 1)});
    EXPECT_LT(hidden.depth[i], knee_depth - 250.0);
    EXPECT_FALSE(joint_visible(hidden.depth, 48, px, knee_depth, 2));
    EXPECT_NE(hidden.image.pixels(), plain.image.pixels());
    const Solid behind{shape, knee - 600.0 * towards, {120, 120, 150}, 0.3, {0.5, 0.3, 0.1}};
    const RenderedCrop kept =
        render_person(pose, s.crop, look, 1, {std::span<const Solid>(&behind, 1)});
    EXPECT_EQ(kept.depth[i], plain.depth[i]);
  }
}

TEST(PersonRenderer, SolidsKnowWhatTheyContain) {
  const Solid box{Solid::Shape::kBox, {100, 0, 50}, {200, 20, 50}, std::numbers::pi / 2, {1, 1, 1}};
  EXPECT_TRUE(box.contains({100, 150, 60}));  // its long side turned onto +y
  EXPECT_FALSE(box.contains({250, 0, 60}));
  EXPECT_TRUE(box.contains({125, 0, 60}, 10.0));
  const Solid can{Solid::Shape::kCylinder, {0, 0, 100}, {50, 50, 100}, 0.0, {1, 1, 1}};
  EXPECT_TRUE(can.contains({30, 30, 10}));
  EXPECT_FALSE(can.contains({40, 40, 10}));
  EXPECT_FALSE(can.contains({0, 0, 201}));
}

// Blur averages light over the poses between the frame before and this one; it keeps this
// frame's depth, and with the pose before equal to this one it changes the crop by at most
// the rounding of the mean (one level).
TEST(PersonRenderer, MotionBlurMixesThePosesBeforeTheFrame) {
  const auto pose = rest_pose();
  const Shot s = shoot(pose, h36m_camera(5, 1), 48);
  const Look look = look_for(4, "S5/walking_1", 1);
  const RenderedCrop sharp = render_person(pose, s.crop, look, 9);
  std::vector<Eigen::Vector3d> before = pose;
  const RenderedCrop still = render_person(pose, s.crop, look, 9, {{}, &before, 4});
  for (std::size_t k = 0; k < sharp.image.pixels().size(); ++k) {
    EXPECT_LE(std::abs(sharp.image.pixels()[k].g - still.image.pixels()[k].g), 1) << k;
  }
  for (auto& p : before) p.x() += 150.0;  // the body 150 mm aside 40 ms before
  const RenderedCrop blurred = render_person(pose, s.crop, look, 9, {{}, &before, 4});
  EXPECT_EQ(blurred.depth, sharp.depth);
  Index changed = 0;
  for (std::size_t k = 0; k < sharp.image.pixels().size(); ++k)
    changed += sharp.image.pixels()[k] == blurred.image.pixels()[k] ? 0 : 1;
  EXPECT_GT(changed, 48 * 48 / 20);
  EXPECT_THROW(render_person(pose, s.crop, look, 9, {{}, &before, 0}), Error);
}

TEST(PersonRenderer, DownsamplingAveragesBlocks) {
  io::Image img(4, 2, {0, 0, 0});
  img.at(0, 0) = {4, 8, 12};
  img.at(1, 1) = {4, 0, 0};
  const io::Image d = downsample2(img);
  ASSERT_EQ(d.width(), 2);
  EXPECT_EQ(d.at(0, 0), (io::Rgb{2, 2, 3}));
  EXPECT_EQ(d.at(1, 0), (io::Rgb{0, 0, 0}));
}

TEST(VideoWorld, WalkingStandsOnTheFloorUprightOnRealData) {
  ERD_REQUIRE_DATA(dir);
  const data::Motion m = data::H36mDataset(dir).load({5, "walking", 1});
  const WorldMotion w = place_in_world(m.frames, 1);
  EXPECT_LT(w.floor_cost, 20.0);
  Index on_floor = 0;
  double xmin = 1e9, xmax = -1e9;
  for (const auto& p : w.joints) {
    double low = 1e9;
    for (Index j : {3, 4, 5, 8, 9, 10}) low = std::min(low, p[static_cast<std::size_t>(j)].z());
    on_floor += std::abs(low - 40.0) < 15.0;
    EXPECT_GT(p[15].z(), p[0].z() + 400.0);  // the head above the pelvis
    xmin = std::min(xmin, p[0].x());
    xmax = std::max(xmax, p[0].x());
  }
  EXPECT_GT(on_floor, static_cast<Index>(0.4 * static_cast<double>(w.joints.size())));
  EXPECT_NEAR(xmin + xmax, 0.0, 1e-6);  // centred
  // Standing height: the head top about 1.5-1.7 m up (docs/spec/video.md 2.4: median 1580 mm).
  EXPECT_GT(w.joints[500][15].z(), 1400.0);
  EXPECT_LT(w.joints[500][15].z(), 1800.0);
}

}  // namespace
}  // namespace erd::video
