#include "erd/io/bvh_h36m.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "erd/core/error.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/kinematics/rotation.h"

namespace erd::io {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Shifts a by multiples of 360 degrees to within 180 of `previous`.
double unwrap(double a, double previous) { return a - 360.0 * std::round((a - previous) / 360.0); }

// Euler angles (degrees) of M in `order`, continuous with `previous`: the primary solution
// or its twin (a + 180, 180 - b, c + 180), whichever moves less after unwrapping.
Eigen::Vector3d continuous_euler(const Eigen::Matrix3d& M, kinematics::EulerOrder order,
                                 const Eigen::Vector3d* previous) {
  Eigen::Vector3d e = kinematics::rotmat_to_euler(M, order) * kDeg;  // returned by move
  if (!previous) return e;
  Eigen::Vector3d best;
  double best_change = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& c : {e, Eigen::Vector3d(e[0] + 180.0, 180.0 - e[1], e[2] + 180.0)}) {
    Eigen::Vector3d u;
    for (int k = 0; k < 3; ++k) u[k] = unwrap(c[k], (*previous)[k]);
    const double change = (u - *previous).cwiseAbs().sum();
    if (change < best_change) {
      best_change = change;
      best = u;
    }
  }
  return best;
}

bool is_site(const kinematics::Skeleton& s, Index j) {
  for (Index k = 0; k < s.size(); ++k) {
    if (s.joint(k).parent == j) return false;
  }
  return j > 0;
}

}  // namespace

Bvh h36m_to_bvh(const Frames& frames, const H36mBvhOptions& options) {
  return motion_to_bvh(kinematics::h36m_skeleton(), frames, options);
}

Bvh motion_to_bvh(const kinematics::Skeleton& skeleton, const Frames& frames,
                  const H36mBvhOptions& options) {
  ERD_CHECK(frames.cols() == 3 + 3 * skeleton.size(), ErrorKind::kShape, "BVH export: frames have ",
            frames.cols(), " dims, the skeleton of ", skeleton.size(), " joints needs ",
            3 + 3 * skeleton.size());
  ERD_CHECK(frames.rows() >= 1 && options.fps > 0 && options.scale > 0 && options.root_steps > 0,
            ErrorKind::kInvalidArgument,
            "BVH export: needs at least one frame, a positive rate, scale and root steps");
  Bvh bvh;
  bvh.frames = frames.rows();
  bvh.frame_time = 1.0 / options.fps;
  for (Index j = 0; j < skeleton.size(); ++j) {
    BvhNode n;
    n.parent = skeleton.joint(j).parent;
    n.offset = skeleton.joint(j).offset * options.scale;
    n.end_site = is_site(skeleton, j);
    n.name = n.end_site ? "" : skeleton.joint(j).name;
    n.first_value = bvh.channels;
    using C = BvhChannel;
    if (j == 0) {
      n.offset = Eigen::Vector3d::Zero();
      n.channels = {C::kXposition, C::kYposition, C::kZposition,
                    C::kYrotation, C::kZrotation, C::kXrotation};
    } else if (!n.end_site) {
      n.channels = {C::kZrotation, C::kYrotation, C::kXrotation};
    }
    bvh.channels += static_cast<Index>(n.channels.size());
    bvh.nodes.push_back(std::move(n));
  }
  Frames increments = frames;
  if (options.root_steps != 1.0) {
    for (Index t = 0; t < increments.rows(); ++t) {
      for (Index d = 0; d < 6; ++d) increments(t, d) *= static_cast<float>(options.root_steps);
    }
  }
  const kinematics::RootTrajectory traj = kinematics::integrate_root(increments);
  double lift = 0.0;
  if (options.lift) {
    const Frames p = kinematics::global_joint_positions(skeleton, frames);
    double lowest = std::numeric_limits<double>::infinity();
    for (Index t = 0; t < p.rows(); ++t) {
      for (Index j = 0; j < skeleton.size(); ++j)
        lowest = std::min(lowest, static_cast<double>(p(t, 3 * j + 1)));
    }
    lift = -lowest;
  }
  bvh.values.assign(static_cast<std::size_t>(bvh.frames * bvh.channels), 0.0);
  std::vector<Eigen::Vector3d> previous(static_cast<std::size_t>(skeleton.size()));
  for (Index t = 0; t < bvh.frames; ++t) {
    double* row = bvh.values.data() + t * bvh.channels;
    const Eigen::Vector3d p = traj.position[t];
    row[0] = p.x() * options.scale;
    row[1] = (p.y() + lift) * options.scale;
    row[2] = p.z() * options.scale;
    for (Index j = 0; j < skeleton.size(); ++j) {
      const BvhNode& n = bvh.nodes[j];
      if (n.end_site) continue;
      // Column convention: the data's row-convention rotation transposed
      // (docs/spec/formats.md 3.4).
      Eigen::Matrix3d M;
      kinematics::EulerOrder order;
      Index at;
      if (j == 0) {
        M = traj.rotation[t].transpose();
        order = kinematics::EulerOrder::kYzx;
        at = 3;
      } else {
        const Index d = kinematics::h36m_rotation_dim(j);
        M = kinematics::expmap_to_rotmat({frames(t, d), frames(t, d + 1), frames(t, d + 2)})
                .transpose();
        order = kinematics::EulerOrder::kZyx;
        at = n.first_value;
      }
      const Eigen::Vector3d e = continuous_euler(M, order, t > 0 ? &previous[j] : nullptr);
      previous[j] = e;
      for (int k = 0; k < 3; ++k) row[at + k] = e[k];
    }
  }
  return bvh;
}

}  // namespace erd::io
