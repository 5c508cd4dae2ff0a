// File: eval/motion_stats.h
//
// Checks of long generated motion (ERD section 4 says LSTM-3LR "converges to the mean
// pose" and CRBM "drifts to unrealistic motion"): whether it freezes (mean joint speed far
// below the data's), whether it jitters (acceleration far above the data's) and whether it
// explodes (far from every training pose). All work on
// root-relative joint positions of the H3.6M skeleton (forward kinematics, mm).
//
// Each mean has a per-frame form, for checks over sliding windows (eval/long_term.h) that
// must find where a motion freezes rather than average it away. The means are computed
// from the same loop, in the same order, so they do not depend on the per-frame forms'
// rounding.
#pragma once

#include <vector>

#include "erd/core/frames.h"

namespace erd::eval {

// Mean over joints and consecutive frame pairs of |p(t+1) - p(t)| * fps: mm/s.
double mean_joint_speed(const Frames& expmap, double fps);

// The same per frame pair: out[t] = mean over joints of |p(t+1) - p(t)| * fps for
// t = 0 .. T-2 (mm/s).
std::vector<double> joint_speeds(const Frames& expmap, double fps);

// Mean over joints and consecutive frame triples of |p(t+1) - 2 p(t) + p(t-1)| * fps^2:
// mm/s^2. Jitter (frames that hop back and forth) shows here far above the data's while
// the speed may look normal.
double mean_joint_acceleration(const Frames& expmap, double fps);

// The same per frame triple: out[t - 1] = mean over joints of |p(t+1) - 2 p(t) + p(t-1)| *
// fps^2 for t = 1 .. T-2 (mm/s^2).
std::vector<double> joint_accelerations(const Frames& expmap, double fps);

// For each query frame, the smallest mean per-joint distance (mm) to any database frame
// (every `stride`-th frame of each sequence); returns the mean over the query frames.
double nearest_pose_distance(const Frames& query, const std::vector<Frames>& database,
                             Index stride);

// The same per query frame: out[t] is frame t's smallest mean per-joint distance (mm).
std::vector<double> nearest_pose_distances(const Frames& query, const std::vector<Frames>& database,
                                           Index stride);

}  // namespace erd::eval
