// File: video/person_renderer.h
//
// Renders the person crop of a Human3.6M-like video frame (docs/spec/video.md 4): the body as
// capsules between joints (4.2) ray-cast with exact self-occlusion, Lambert shading under one
// directional light, inside a textured room (floor and walls, static in the world), with sensor
// noise. Only the crop's pixels are computed, through a crop camera (camera.h), so the cost grows
// with the crop, not with the 1000-pixel frame.
//
// Left and right limbs look alike on purpose (4.3): the same colours, stripes and radii, and
// both hands the same length, so a single frame leaves left and right ambiguous, which is what
// the paper's ERD resolves over time. Everything random comes from Rng keyed by the look's
// seed (appearance: seed and sequence; background: also the camera; noise: also the frame),
// so a frame is a pure function of (sequence, camera, frame, seed).
//
// A scene may add static solids (furniture, world.h), ray-cast into the same depth buffer as
// the body, so a chair in front of a leg hides it, and motion blur: the average light of
// renders at poses interpolated between the frame before and this one (video/render_options.h).
// Both stay pure functions of the same inputs; without them the crop is the plain one, to the
// bit.
//
//   const video::Look look = video::look_for(seed, "S5/walking_1", 3);
//   video::RenderedCrop c = video::render_person(world.joints[t], cam.crop(x0, y0, side, 128),
//                                                look, video::frame_noise_seed(look, t));
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/io/image.h"
#include "erd/video/camera.h"

namespace erd::video {

struct Garment {
  Eigen::Vector3d colour;    // linear RGB in [0, 1]
  double stripe_period = 0;  // mm along the limb; 0: plain
  double stripe_contrast = 0;
};

struct Look {
  Garment top, bottom, shoes;
  Eigen::Vector3d skin;
  bool long_sleeves = true;
  double radius_scale = 1.0, torso_width = 1.0;
  Eigen::Vector3d light;  // unit vector towards the light
  double light_intensity = 0.8, ambient = 0.25;
  Eigen::Vector3d floor_a, floor_b, wall;  // room colours
  double floor_tile = 500;                 // mm
  double noise_sigma = 3;                  // on 0..255
  std::uint64_t background_seed = 0, noise_seed = 0;
};

// The look of a sequence seen from a camera, drawn from the seed (docs/spec/video.md 4.3).
Look look_for(std::uint64_t seed, const std::string& sequence, int camera);
// The noise stream of one frame.
std::uint64_t frame_noise_seed(const Look& look, Index frame);

struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
  const Garment* garment;  // null: skin
};
// The body of one pose (32 joints, world mm) as capsules (docs/spec/video.md 4.2).
std::vector<Capsule> body_capsules(const std::vector<Eigen::Vector3d>& joints, const Look& look);

// A static solid standing upright: a box (half extents `half` along its own x, y and z, its x
// axis turned by `yaw` about +z) or a vertical cylinder (radius half.x(), half height half.z()),
// centred at `centre` (world mm), plain coloured.
struct Solid {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  Eigen::Vector3d centre, half;
  double yaw = 0.0;
  Eigen::Vector3d colour;  // linear RGB in [0, 1]
  // Whether the world point lies inside, the solid grown by `margin` mm (collision tests).
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;
};

// What a crop shows besides the body in the pose of its frame.
struct Scene {
  std::span<const Solid> solids;  // furniture, static in the world
  // Motion blur: with blur_samples = N > 1 the crop averages, in linear light before the sensor
  // noise, the renders at the poses before + k/N (joints - before), k = 1..N (the last is the
  // frame itself, whose depth the crop keeps); N times the ray casting. before: [32], or null
  // (no blur).
  const std::vector<Eigen::Vector3d>* before = nullptr;
  Index blur_samples = 1;
};

struct RenderedCrop {
  io::Image image;
  // [size * size] camera depth of the nearest hit of the body or a solid, +inf where none.
  std::vector<double> depth;
};
RenderedCrop render_person(const std::vector<Eigen::Vector3d>& joints, const Camera& crop,
                           const Look& look, std::uint64_t noise_seed, const Scene& scene = {});

// 2x2 block averages: the coarse input of the two-scale networks (docs/spec/video.md 4.1 step 8).
io::Image downsample2(const io::Image& image);

}  // namespace erd::video
