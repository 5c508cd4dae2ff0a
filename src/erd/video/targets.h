// File: video/targets.h
//
// What the video networks learn and are scored on (docs/spec/video.md 4.4, 5, 6): the 14 joints,
// the person box (a square around their projections), the crop around it (the box enlarged by 4/3,
// so the heat-map grid is its central 3/4), Gaussian heat maps on N x N grids over the box, and
// joint visibility from the renderer's depth.
//
// At test time the paper's boxes come from a tracker, not from the true joints: tracker_box
// gives a box that lags behind the tight one and drifts (video/render_options.h).
//
//   const PersonBox box = person_box(joints_2d);
//   std::vector<float> maps = heat_maps(joints_2d, box, 12, 1.0);   // [14, 12, 12]
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"
#include "erd/video/camera.h"

namespace erd::video {

// Head, neck, shoulders L/R, elbows L/R, wrists L/R, hips L/R, knees L/R, ankles L/R
// (indices in the 32-joint skeleton, docs/spec/video.md 6).
inline constexpr std::array<Index, 14> kVideoJoints = {15, 13, 17, 25, 18, 26, 19,
                                                       27, 6,  1,  7,  2,  8,  3};
inline constexpr Index kVideoJointCount = 14;
// Positions in kVideoJoints of the PCK normaliser's joints: left hip (6), right shoulder (25).
inline constexpr Index kLeftHipSlot = 8, kRightShoulderSlot = 3;

struct PersonBox {
  double x0 = 0, y0 = 0, side = 0;  // image pixels, square
  Eigen::Vector2d centre() const { return {x0 + side / 2, y0 + side / 2}; }
};

// The square whose centre is the midpoint of the joints' extremes and whose side is 1.15 x
// the larger of their width and height.
PersonBox person_box(const std::vector<Eigen::Vector2d>& joints);
// The box of a pose (32 joints, world mm): of its 14 video joints as the camera sees them.
PersonBox person_box(const std::vector<Eigen::Vector3d>& pose, const Camera& camera);

// A tracker's box (the model of --tracker-box): the tight box followed with a lag, plus a slow
// drift and a little per-frame jitter. In steps of 25 fps frames:
// - lag: centre and side are the means of the tight boxes of the last steps, weighted
//   exp(-k / lag) for k steps back down to 1 % (a first-order low-pass; a box moving steadily
//   is followed 1.5 steps, 60 ms, late at lag 2);
// - drift: the centre moves by `drift` x side (per axis) and the side by a factor
//   exp(drift x n) with n a unit-variance Gaussian process, white noise low-passed with weights
//   exp(-k / drift_steps);
// - jitter: white Gaussian noise of `jitter` x side on the centre.
// All noise comes from (stream, step), so a box is a pure function of (poses, frame, stream).
struct TrackerModel {
  double lag = 2.0;           // steps: the time constant, 80 ms
  double drift = 0.04;        // of the side
  double drift_steps = 10.0;  // correlation time of the drift (0.4 s)
  double jitter = 0.01;       // of the side
};
// poses: the sequence's [T][32] world joints; frame: the one boxed; step: frames between two
// tracker steps (1 for 25 fps poses, 2 for 50 fps); stream: the noise key of the sequence and
// camera. Near the start only the frames there are enter the means.
PersonBox tracker_box(const std::vector<std::vector<Eigen::Vector3d>>& poses, Index frame,
                      Index step, const Camera& camera, std::uint64_t stream,
                      const TrackerModel& model = {});
// The noise key of the tracker of a sequence ("S5/walking_1") seen by a camera.
std::uint64_t tracker_stream(std::uint64_t seed, const std::string& sequence, int camera);

// The crop rendered for a box: enlarged by 4/3 about its centre.
PersonBox crop_of(const PersonBox& box);

// The point moved to the nearest point of the box (forecast targets that leave the box of the
// frame seen are drawn at its border, docs/spec/video.md 4.4).
Eigen::Vector2d clamp_to_box(const Eigen::Vector2d& p, const PersonBox& box);

// Grid coordinates of a point: (p - box origin) / side * N, continuous.
Eigen::Vector2d to_grid(const Eigen::Vector2d& p, const PersonBox& box, Index n);

// [K, N, N] row-major: exp(-((j + 0.5 - gx)^2 + (i + 0.5 - gy)^2) / (2 sigma^2)) per joint,
// peak at most 1, not normalised (docs/spec/video.md 5).
std::vector<float> heat_maps(const std::vector<Eigen::Vector2d>& joints, const PersonBox& box,
                             Index n, double sigma);

// The image pixel of a map's highest-scoring cell (its centre; the first maximum in row order),
// the decoding of docs/spec/video.md 5. map: [n, n].
Eigen::Vector2d map_argmax(const float* map, Index n, const PersonBox& box);
// The image pixel of the centre of cell `cell` (row-major) of an n x n grid over the box.
Eigen::Vector2d cell_pixel(Index cell, Index n, const PersonBox& box);
// The centre of the cell a point falls in (clamped to the grid): the Oracle of
// docs/spec/video.md 1.5.
Eigen::Vector2d cell_centre(const Eigen::Vector2d& p, const PersonBox& box, Index n);

// Visibility (docs/spec/video.md 5): visible when the body's depth at the joint's crop pixel is at
// least the joint's depth minus its local body radius and 20 mm. depth: [size * size] from
// render_person; joint_depth: camera z of the joint; pixel: its crop pixel; body_scale: how much
// wider than the 4.2 table this body is (the look's radius scale, times its torso width for the
// joints inside the torso).
bool joint_visible(const std::vector<double>& depth, Index size, const Eigen::Vector2d& pixel,
                   double joint_depth, Index skeleton_joint, double body_scale = 1.0);

}  // namespace erd::video
