// File: video/person_renderer.h
//
// Renders the person crop of a Human3.6M-like video frame (video.md 4): the body as capsules
// between joints (4.2) ray-cast with exact self-occlusion, Lambert shading under one
// directional light, inside a textured room (floor and walls, static in the world), with
// sensor noise. Only the crop's pixels are computed, through a crop camera (camera.h), so the
// cost grows with the crop, not with the 1000-pixel frame.
//
// Left and right limbs look alike on purpose (4.3): the same colours, stripes and radii, and
// both hands the same length, so a single frame leaves left and right ambiguous, which is what
// the paper's ERD resolves over time. Everything random comes from Rng keyed by the look's
// seed (appearance: seed and sequence; background: also the camera; noise: also the frame),
// so a frame is a pure function of (sequence, camera, frame, seed).
//
//   const video::Look look = video::look_for(seed, "S5/walking_1", 3);
//   video::RenderedCrop c = video::render_person(world.joints[t], cam.crop(x0, y0, side, 128),
//                                                look, video::frame_noise_seed(look, t));
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/io/image.h"
#include "erd/video/camera.h"

namespace erd::video {

struct Garment {
  Eigen::Vector3d colour;  // linear RGB in [0, 1]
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
  double floor_tile = 500;                  // mm
  double noise_sigma = 3;                   // on 0..255
  std::uint64_t background_seed = 0, noise_seed = 0;
};

// The look of a sequence seen from a camera, drawn from the seed (video.md 4.3).
Look look_for(std::uint64_t seed, const std::string& sequence, int camera);
// The noise stream of one frame.
std::uint64_t frame_noise_seed(const Look& look, Index frame);

struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
  const Garment* garment;  // null: skin
};
// The body of one pose (32 joints, world mm) as capsules (video.md 4.2).
std::vector<Capsule> body_capsules(const std::vector<Eigen::Vector3d>& joints, const Look& look);

struct RenderedCrop {
  io::Image image;
  std::vector<double> depth;  // [size * size] camera depth of the nearest body hit, +inf where none
};
RenderedCrop render_person(const std::vector<Eigen::Vector3d>& joints, const Camera& crop,
                           const Look& look, std::uint64_t noise_seed);

// 2x2 block averages: the coarse input of the two-scale networks (video.md 4.1 step 8).
io::Image downsample2(const io::Image& image);

}  // namespace erd::video
