// File: eval/motion_stats.h
//
// Checks of long generated motion (ERD section 4 says LSTM-3LR "converges to the mean
// pose" and CRBM "drifts to unrealistic motion"): whether it freezes (mean joint speed far
// below the data's), whether it jitters (acceleration far above the data's) and whether it
// explodes (far from every training pose). All work on
// root-relative joint positions of the H3.6M skeleton (forward kinematics, mm).
#pragma once

#include <vector>

#include "erd/core/frames.h"

namespace erd::eval {

// Mean over joints and consecutive frame pairs of |p(t+1) - p(t)| * fps: mm/s.
double mean_joint_speed(const Frames& expmap, double fps);

// Mean over joints and consecutive frame triples of |p(t+1) - 2 p(t) + p(t-1)| * fps^2:
// mm/s^2. Jitter (frames that hop back and forth) shows here far above the data's while
// the speed may look normal.
double mean_joint_acceleration(const Frames& expmap, double fps);

// For each query frame, the smallest mean per-joint distance (mm) to any database frame
// (every `stride`-th frame of each sequence); returns the mean over the query frames.
double nearest_pose_distance(const Frames& query, const std::vector<Frames>& database,
                             Index stride);

}  // namespace erd::eval
