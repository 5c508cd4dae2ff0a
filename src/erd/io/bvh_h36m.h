// File: io/bvh_h36m.h
//
// Human3.6M exp-map motion as BVH (docs/spec/formats.md 3): one ROOT (Hips) with 6 channels, 24
// rotating JOINTs, the 7 "Site" leaves as End Sites; 78 values a frame; millimetres, +y up,
// the body facing +z. The root trajectory comes from integrating the per-frame increments
// at the data's own rate (never subsample before integrating); rotations are the column-
// convention transposes of the exp maps, decomposed in the orders that keep the middle
// angle away from +-90 degrees (root YZX, joints ZYX, docs/spec/formats.md 3.4), with each angle
// unwrapped against the previous frame so there are no 360-degree jumps.
#pragma once

#include "erd/core/frames.h"
#include "erd/io/bvh.h"
#include "erd/kinematics/skeleton.h"

namespace erd::io {

struct H36mBvhOptions {
  double fps = 50.0;   // rate of the frames (and of their root increments)
  bool lift = true;    // shift the root so the lowest joint over the clip is at y = 0
  double scale = 1.0;  // multiplies offsets and positions (0.001: metres)
  // Raw steps each frame's root increment stands for: 2 for a 25 fps stream kept from 50 fps
  // data (docs/spec/protocol.md 1.3), which is what every model trained on Human3.6M predicts; the
  // increments are scaled by it before integrating, so the body travels at its true speed.
  double root_steps = 1.0;
};

Bvh h36m_to_bvh(const Frames& frames, const H36mBvhOptions& options);

// The same for any skeleton in the Human3.6M frame layout (3 + 3J dims, e.g. an imported
// BVH, io/bvh_motion.h): leaves become End Sites, every other joint gets ZYX rotations.
Bvh motion_to_bvh(const kinematics::Skeleton& skeleton, const Frames& frames,
                  const H36mBvhOptions& options);

}  // namespace erd::io
