// File: kinematics/rotation.h
//
// Conversions between the rotation representations erd uses: exponential map (rotation
// vector, radians), rotation matrix, unit quaternion and Tait-Bryan Euler angles.
// Everything is double precision and stable near 0 and near pi.
//
// Convention: these are the usual column-vector rotation matrices, R * v rotates v by
// |r| radians about r/|r|. (The Human3.6M data compose them in the row-vector form; see
// forward_kinematics.h.)
//
// Two functions reproduce the evaluation protocol exactly (docs/spec/protocol.md 4.2-4.3) and must
// not be "improved": expmap_to_rotmat_protocol keeps the reference's float32 epsilon, and
// rotmat_to_euler_protocol keeps its formula and exact-equality gimbal branch.
#pragma once

#include <array>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace erd::kinematics {

// Rodrigues' formula, with series expansions for small angles (exact orthonormal result).
Eigen::Matrix3d expmap_to_rotmat(const Eigen::Vector3d& r);
// The inverse, returning the rotation vector with angle in [0, pi]. Near pi it goes through
// the quaternion, so the axis stays accurate where sin(theta) vanishes.
Eigen::Vector3d rotmat_to_expmap(const Eigen::Matrix3d& R);

Eigen::Quaterniond expmap_to_quat(const Eigen::Vector3d& r);
// Returns the rotation vector with angle in [0, pi] (q and -q give the same result).
Eigen::Vector3d quat_to_expmap(const Eigen::Quaterniond& q);

// Tait-Bryan orders, named by the axes in multiplication order: kZyx means
// R = Rz(e[0]) * Ry(e[1]) * Rx(e[2]) (intrinsic z, then y', then x''), which is how a BVH
// channel list "Zrotation Yrotation Xrotation" composes.
enum class EulerOrder { kXyz, kXzy, kYxz, kYzx, kZxy, kZyx };

std::string_view euler_order_name(EulerOrder order);  // "XYZ", ...

Eigen::Matrix3d euler_to_rotmat(const Eigen::Vector3d& angles, EulerOrder order);
// The middle angle is in [-pi/2, pi/2], the outer two in (-pi, pi]. At gimbal lock (middle
// angle at +-pi/2) the last angle is set to 0 and the first carries the combined rotation.
Eigen::Vector3d rotmat_to_euler(const Eigen::Matrix3d& R, EulerOrder order);

// The protocol's `expmap2rotmat`: axis r / (|r| + eps) with eps = float32 epsilon = 2^-23,
// so R is very slightly non-orthogonal (docs/spec/protocol.md 4.2). Used only by the metric.
Eigen::Matrix3d expmap_to_rotmat_protocol(const Eigen::Vector3d& r);
// The protocol's `rotmat2euler` (docs/spec/protocol.md 4.3): returns (E1, E2, E3) with
// R^T = Rz(E3) * Ry(E2) * Rx(E1); gimbal branch on exact R(0,2) == +-1.
Eigen::Vector3d rotmat_to_euler_protocol(const Eigen::Matrix3d& R);

// The float32 epsilon of the protocol, 2^-23.
inline constexpr double kProtocolEps = 1.1920928955078125e-07;

}  // namespace erd::kinematics
