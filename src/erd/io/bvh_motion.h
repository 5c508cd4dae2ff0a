// File: io/bvh_motion.h
//
// Any BVH file in the shared motion representation (docs/spec/formats.md 4): one exp-map triple per
// node in the Human3.6M layout (dims 0-2 root translation increment, dims 3j+3 .. 3j+5 the
// rotation of node j, the root's as an increment), in the row convention of the data set
// (r = log(M^T) for a column-convention local rotation M), End Sites included as
// never-rotating joints. For erd's own Human3.6M BVH this is exactly the 99-dim frame.
// Resampling works on absolute poses (slerp of every rotation, lerp of the root position),
// never on increments.
//
//   io::BvhMotion m = io::bvh_to_motion(io::read_bvh("01_01.bvh"), {25.0, 1.0});
#pragma once

#include "erd/core/frames.h"
#include "erd/io/bvh.h"
#include "erd/kinematics/skeleton.h"

namespace erd::io {

struct BvhImportOptions {
  double fps = 0.0;    // target rate; 0 keeps the file's
  double scale = 1.0;  // multiplies offsets and positions (e.g. to millimetres)
};

struct BvhMotion {
  kinematics::Skeleton skeleton;
  Frames frames;  // [T, 3 + 3 * nodes]
  double fps;
};

BvhMotion bvh_to_motion(const Bvh& bvh, const BvhImportOptions& options);

}  // namespace erd::io
