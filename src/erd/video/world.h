// File: video/world.h
//
// A Human3.6M exp-map sequence put back into a world like the capture room's (video.md 2.4):
// the files drop the first frame's absolute root, so forward kinematics gives the scene in the
// first pelvis's frame, tilted from the vertical by up to 30 degrees. We find the vertical by
// a floor-contact fit (the direction along which the lowest foot point is most constant over
// the frames that have a foot down), rotate it to +z with a proper rotation (no mirroring),
// put the shoe soles on z = 0, centre the trajectory on the origin and turn it by a yaw drawn
// from the seed. Millimetres; joints in the 32-joint skeleton order.
//
//   const video::WorldMotion w = video::place_in_world(raw_50fps, seed);
//   w.joints[t][15];   // the head at frame t, z up
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "erd/core/frames.h"

namespace erd::video {

struct WorldMotion {
  std::vector<std::vector<Eigen::Vector3d>> joints;  // [T][32]
  Eigen::Vector3d up_fk;     // the fitted vertical in the forward-kinematics frame
  double floor_cost = 0.0;   // mm: spread of the lowest foot point (video.md flags > 20)
  double yaw = 0.0;          // radians about +z, from the seed
};

// raw: [T, 99] exp-map frames (any rate); foot_radius lifts the soles onto the floor.
WorldMotion place_in_world(const Frames& raw, std::uint64_t seed, double foot_radius = 40.0);

}  // namespace erd::video
