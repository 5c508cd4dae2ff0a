#include "erd/eval/motion_stats.h"

#include <cmath>
#include <limits>

#include "erd/core/error.h"
#include "erd/kinematics/forward_kinematics.h"

namespace erd::eval {
namespace {

// Root-relative joint positions of every frame: [T, 3J] in double.
std::vector<double> positions(const Frames& expmap, Index stride = 1) {
  const auto& skeleton = kinematics::h36m_skeleton();
  std::vector<double> out;
  for (Index t = 0; t < expmap.rows(); t += stride) {
    for (const auto& p : kinematics::joint_positions_root_relative(skeleton, expmap.row(t))) {
      out.insert(out.end(), {p.x(), p.y(), p.z()});
    }
  }
  return out;
}

}  // namespace

double mean_joint_speed(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 2, ErrorKind::kInvalidArgument,
            "mean_joint_speed: needs 2 frames or more");
  const std::vector<double> p = positions(expmap);
  const Index J = kinematics::kH36mJoints;
  double sum = 0.0;
  for (Index t = 0; t + 1 < expmap.rows(); ++t) {
    for (Index j = 0; j < J; ++j) {
      double sq = 0.0;
      for (Index c = 0; c < 3; ++c) {
        const double d = p[(t + 1) * 3 * J + 3 * j + c] - p[t * 3 * J + 3 * j + c];
        sq += d * d;
      }
      sum += std::sqrt(sq);
    }
  }
  return sum / static_cast<double>((expmap.rows() - 1) * J) * fps;
}

double mean_joint_acceleration(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 3, ErrorKind::kInvalidArgument,
            "mean_joint_acceleration: needs 3 frames or more");
  const std::vector<double> p = positions(expmap);
  const Index J = kinematics::kH36mJoints, W = 3 * J;
  double sum = 0.0;
  for (Index t = 1; t + 1 < expmap.rows(); ++t) {
    for (Index j = 0; j < J; ++j) {
      double sq = 0.0;
      for (Index c = 0; c < 3; ++c) {
        const Index k = 3 * j + c;
        const double a = p[(t + 1) * W + k] - 2.0 * p[t * W + k] + p[(t - 1) * W + k];
        sq += a * a;
      }
      sum += std::sqrt(sq);
    }
  }
  return sum / static_cast<double>((expmap.rows() - 2) * J) * fps * fps;
}

double nearest_pose_distance(const Frames& query, const std::vector<Frames>& database,
                             Index stride) {
  ERD_CHECK(stride >= 1 && query.rows() >= 1, ErrorKind::kInvalidArgument,
            "nearest_pose_distance: bad arguments");
  const Index J = kinematics::kH36mJoints;
  const std::vector<double> q = positions(query);
  std::vector<double> db;
  for (const auto& s : database) {
    const auto p = positions(s, stride);
    db.insert(db.end(), p.begin(), p.end());
  }
  ERD_CHECK(!db.empty(), ErrorKind::kInvalidArgument, "nearest_pose_distance: empty database");
  const Index n = static_cast<Index>(db.size()) / (3 * J);
  double total = 0.0;
  for (Index t = 0; t < query.rows(); ++t) {
    double best = std::numeric_limits<double>::infinity();
    for (Index k = 0; k < n; ++k) {
      double s = 0.0;
      for (Index j = 0; j < J; ++j) {
        double sq = 0.0;
        for (Index c = 0; c < 3; ++c) {
          const double d = q[t * 3 * J + 3 * j + c] - db[k * 3 * J + 3 * j + c];
          sq += d * d;
        }
        s += std::sqrt(sq);
      }
      best = std::min(best, s / static_cast<double>(J));
    }
    total += best;
  }
  return total / static_cast<double>(query.rows());
}

}  // namespace erd::eval
