// File: kinematics/forward_kinematics.h
//
// Forward kinematics of exp-map poses, in the corrected form of docs/spec/protocol.md 8.2: bone
// offsets are rotated by the parent's global rotation and never have pose values added
// to them (the "rotations added to offsets" bug of the reference fkl, 8.3).
//
// The data compose rotations in the row-vector convention: with R_j = Rodrigues(r_j),
//   G_j = R_j * G_parent,   p_j = G_parent^T * o_j + p_parent   (column vectors),
// so the root's global rotation G_0 and position p_0 come from integrating the per-frame
// root increments (dims 0-5), or are I and 0 for root-relative poses. Units: mm, radians.
//
//   RootTrajectory traj = integrate_root(frames);               // global root per frame
//   auto p = joint_positions(h36m_skeleton(), frames.row(t), traj.rotation[t], traj.position[t]);
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "erd/core/frames.h"
#include "erd/kinematics/skeleton.h"

namespace erd::kinematics {

// Joint positions [J] of one frame laid out as Human3.6M (exp map of joint j at 3j+3).
// root_rotation is G_0 and root_position p_0 (before the root's own offset is added).
std::vector<Eigen::Vector3d> joint_positions(const Skeleton& skeleton, std::span<const float> frame,
                                             const Eigen::Matrix3d& root_rotation,
                                             const Eigen::Vector3d& root_position);

// Root-relative form: dims 0-5 ignored, G_0 = I, p_0 = 0 (the pose the metric sees).
std::vector<Eigen::Vector3d> joint_positions_root_relative(const Skeleton& skeleton,
                                                           std::span<const float> frame);

// The global root of every frame, integrated from the increments as the reference's
// revertCoordinateSpace does (docs/spec/protocol.md 1.2): from R = I, T = 0,
//   R_t = exp(rot_t) * R_{t-1},   T_t = T_{t-1} + R_{t-1}^T * trans_t.
struct RootTrajectory {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> position;
};
RootTrajectory integrate_root(const Frames& frames);

// Positions of all joints of all frames, with the integrated root: [T, 3J], xyz per joint.
Frames global_joint_positions(const Skeleton& skeleton, const Frames& frames);

}  // namespace erd::kinematics
