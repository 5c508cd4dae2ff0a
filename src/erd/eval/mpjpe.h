// File: eval/mpjpe.h
//
// Mean per-joint position error (millimetres) of exp-map predictions, through our forward
// kinematics (kinematics/forward_kinematics.h, the corrected form of protocol.md 8.2) on the
// root-relative pose (dims 0-5 ignored: G_0 = I, p_0 = 0), as the later literature scores
// Human3.6M in 3-D (LTD, HisRepItself).
//
// Joints: the 22 that the literature predicts (HisRepItself `dim_used`): all but the hips
// and the three joints whose position a zero root fixes (0, 1, 6, 11) and the six that sit
// exactly on another joint (16, 20, 23, 24, 28, 31). The literature's printed means divide
// by 32 after copying the ground truth into the four fixed joints and the twins into the six
// duplicates; we average over the 22 joints that carry information. Ours is therefore
// larger than that form (by at most 32/22) and not comparable to it digit for digit.
#pragma once

#include <array>
#include <vector>

#include "erd/core/frames.h"

namespace erd::eval {

inline constexpr std::array<int, 22> kMpjpeJoints = {2,  3,  4,  5,  7,  8,  9,  10, 12, 13, 14,
                                                     15, 17, 18, 19, 21, 22, 25, 26, 27, 29, 30};

// e(t) for t = 0 .. T-1 of one window, mm. gt and pred: [T, 99] exp-map frames.
std::vector<double> mpjpe_frame_errors(const Frames& gt, const Frames& pred);

}  // namespace erd::eval
