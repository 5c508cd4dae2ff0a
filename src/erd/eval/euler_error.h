// File: eval/euler_error.h
//
// The Euler-angle error of the Human3.6M protocol (docs/spec/protocol.md 4), exactly as the
// reference scores it: every exp-map triple (dims 3k+3 .. 3k+5, k = 0..31) of ground truth
// and prediction becomes Euler angles through expmap_to_rotmat_protocol and
// rotmat_to_euler_protocol; dims 0-5 are set to 0; the dims compared are those whose
// population std over the ground-truth frames exceeds 1e-4; the error of frame t is the
// plain L2 norm of the angle differences (radians, no wrapping).
//
// The ERD paper's Table 1 form (docs/spec/baselines.md 4.4, our reading of an unstated metric) is
// the cumulative norm over all frames up to the horizon: sqrt(sum_{t <= t(h)} e(t)^2).
#pragma once

#include <span>
#include <vector>

#include "erd/core/frames.h"

namespace erd::eval {

// [T, 99] exp-map frames -> [T, 99] protocol Euler angles, dims 0-5 zeroed, row-major. Any
// skeleton in the same layout (3 + 3 * joints dims, io/bvh_motion.h) is converted alike.
std::vector<double> to_protocol_euler(const Frames& expmap);

// e(t) for t = 0 .. T-1 of one window. gt and pred: [T, 99] exp-map frames.
std::vector<double> euler_frame_errors(const Frames& gt, const Frames& pred);

// e(t) and its split over the joints, for erd eval --per-joint: joint_sq[t * joints + j] is
// the sum of the squared angle differences of joint j's compared dims at frame t (joint j's
// Euler angles are dims 3j+3 .. 3j+5; joints = (D - 3) / 3), so e(t)^2 is their sum over j.
// Joint 0's dims (the root rotation) and dims 0-2 are never compared: its share is 0.
struct EulerErrors {
  std::vector<double> frame;     // [T] e(t)
  std::vector<double> joint_sq;  // [T * joints]
  Index joints = 0;
};
EulerErrors euler_errors(const Frames& gt, const Frames& pred);

// sqrt(sum of e(t)^2 for t < frames): the Table 1 reading for a horizon of `frames` frames.
double cumulative_error(std::span<const double> frame_errors, Index frames);

}  // namespace erd::eval
