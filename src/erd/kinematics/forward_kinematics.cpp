#include "erd/kinematics/forward_kinematics.h"

#include "erd/core/error.h"
#include "erd/kinematics/rotation.h"

namespace erd::kinematics {
namespace {

Eigen::Vector3d triple(std::span<const float> frame, Index dim) {
  return {frame[static_cast<std::size_t>(dim)], frame[static_cast<std::size_t>(dim + 1)],
          frame[static_cast<std::size_t>(dim + 2)]};
}

void check_frame(const Skeleton& skeleton, std::span<const float> frame) {
  const Index need = 3 * skeleton.size() + 3;
  ERD_CHECK(static_cast<Index>(frame.size()) >= need, ErrorKind::kShape,
            "joint_positions: frame has ", frame.size(), " dims, the skeleton of ", skeleton.size(),
            " joints needs ", need);
}

}  // namespace

std::vector<Eigen::Vector3d> joint_positions(const Skeleton& skeleton, std::span<const float> frame,
                                             const Eigen::Matrix3d& root_rotation,
                                             const Eigen::Vector3d& root_position) {
  check_frame(skeleton, frame);
  const auto n = static_cast<std::size_t>(skeleton.size());
  std::vector<Eigen::Matrix3d> global(n);
  std::vector<Eigen::Vector3d> position(n);
  for (Index j = 0; j < skeleton.size(); ++j) {
    const Joint& joint = skeleton.joint(j);
    const auto u = static_cast<std::size_t>(j);
    if (joint.parent < 0) {
      global[u] = root_rotation;
      position[u] = root_position + joint.offset;
      continue;
    }
    const auto q = static_cast<std::size_t>(joint.parent);
    position[u] = global[q].transpose() * joint.offset + position[q];
    global[u] = expmap_to_rotmat(triple(frame, h36m_rotation_dim(j))) * global[q];
  }
  return position;
}

std::vector<Eigen::Vector3d> joint_positions_root_relative(const Skeleton& skeleton,
                                                           std::span<const float> frame) {
  return joint_positions(skeleton, frame, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
}

RootTrajectory integrate_root(const Frames& frames) {
  ERD_CHECK(frames.cols() >= 6, ErrorKind::kShape, "integrate_root: frames have ", frames.cols(),
            " dims, expected at least 6 (root translation and rotation increments)");
  RootTrajectory out;
  out.rotation.reserve(static_cast<std::size_t>(frames.rows()));
  out.position.reserve(static_cast<std::size_t>(frames.rows()));
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  for (Index t = 0; t < frames.rows(); ++t) {
    const auto row = frames.row(t);
    const Eigen::Matrix3d R_prev = R;
    R = expmap_to_rotmat(triple(row, 3)) * R_prev;
    T = T + R_prev.transpose() * triple(row, 0);
    out.rotation.push_back(R);
    out.position.push_back(T);
  }
  return out;
}

Frames global_joint_positions(const Skeleton& skeleton, const Frames& frames) {
  const RootTrajectory traj = integrate_root(frames);
  Frames out(frames.rows(), 3 * skeleton.size());
  for (Index t = 0; t < frames.rows(); ++t) {
    const auto p =
        joint_positions(skeleton, frames.row(t), traj.rotation[static_cast<std::size_t>(t)],
                        traj.position[static_cast<std::size_t>(t)]);
    for (Index j = 0; j < skeleton.size(); ++j) {
      for (Index c = 0; c < 3; ++c)
        out(t, 3 * j + c) = static_cast<float>(p[static_cast<std::size_t>(j)][c]);
    }
  }
  return out;
}

}  // namespace erd::kinematics
