// File: video/world.h
//
// A Human3.6M exp-map sequence put back into a world like the capture room's (docs/spec/video.md
// 2.4): the files drop the first frame's absolute root, so forward kinematics gives the scene in
// the first pelvis's frame, tilted from the vertical by up to 30 degrees. We find the vertical by a
// floor-contact fit (the direction along which the lowest foot point is most constant over the
// frames that have a foot down), rotate it to +z with a proper rotation (no mirroring), put the
// shoe soles on z = 0, centre the trajectory on the origin and turn it by a yaw drawn from the
// seed. Millimetres; joints in the 32-joint skeleton order.
//
// Two optional parts of the world (video/render_options.h): the bones of a subject scaled
// (the skeleton of the files is the same for every subject), and the furniture of a sequence
// whose actor sits on a chair: static solids, placed from the motion and the seed alone, so
// every camera and frame sees the same room.
//
//   const video::WorldMotion w = video::place_in_world(raw_50fps, seed);
//   w.joints[t][15];   // the head at frame t, z up
//   const auto bones = video::bone_scales(seed, 5, 0.08);
//   const video::WorldMotion v = video::place_in_world(raw_50fps, seed, 40.0, bones);
//   const std::vector<video::Solid> room = video::furniture_for(v.joints, seed, "S5/eating_1");
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/frames.h"
#include "erd/video/person_renderer.h"

namespace erd::video {

struct WorldMotion {
  std::vector<std::vector<Eigen::Vector3d>> joints;  // [T][32]
  Eigen::Vector3d up_fk;  // the fitted vertical in the forward-kinematics frame
  // mm: spread of the lowest foot point (above about 20 is suspect, docs/spec/video.md 2.4)
  double floor_cost = 0.0;
  double yaw = 0.0;  // radians about +z, from the seed
};

// raw: [T, 99] exp-map frames (any rate); foot_radius lifts the soles onto the floor.
// bone_scale: empty, or 32 factors (bone_scales), one per joint for the bone from its parent;
// the root's trajectory is scaled about its start by the legs' factor, so that strides fit
// the legs, and the floor and centre are then found on the scaled joints.
WorldMotion place_in_world(const Frames& raw, std::uint64_t seed, double foot_radius = 40.0,
                           std::span<const double> bone_scale = {});

// Bone-length factors of one subject (video/render_options.h): bone j (parent -> j) is scaled
// by 1 + amount (u_subject + u_j) / 2 with u_subject, u_j ~ U(-1, 1) from (seed, subject): half
// of the spread is the body's size, half its proportions, and each factor lies in 1 +- amount.
// A left bone and its right twin share u_j, so the body stays left/right symmetric
// (docs/spec/video_rendering.md 1). amount in [0, 0.5).
std::array<double, 32> bone_scales(std::uint64_t seed, int subject, double amount);

// The furniture of a sequence (joints: [T][32] world mm at 50 fps, from place_in_world): when
// the actor sits on something for at least 2 s (pelvis 300-850 mm above the floor and both
// thighs within about 43 degrees of horizontal, the hips at most 300 mm above the knees;
// docs/spec/video_rendering.md 3: chair sitting at a 650-700 mm pelvis height, floor sitting at
// 180-210 mm, which this leaves out), a chair or a stool under the pelvis of the longest such
// stretch, facing where the thighs point, and, for half of the sequences, a table in front whose
// top is above the knees. A piece that some joint of the motion passes through (the actor walking
// where it stands, or crouching, feet under the pelvis) is left out, and the table with the seat.
// The choices come from (sequence, seed), so the room is a pure function of them. Empty when the
// actor never sits.
std::vector<Solid> furniture_for(const std::vector<std::vector<Eigen::Vector3d>>& joints,
                                 std::uint64_t seed, const std::string& sequence);

}  // namespace erd::video
