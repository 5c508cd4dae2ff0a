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

// The loop that speed and acceleration share, whether summed per frame or in total: for
// t in [first, last) and every joint j, in t-major order, visit(t, |diff(t, 3j + c)|_c).
// The order is part of the contract: the means sum the norms in exactly this order, so
// their results do not change with the per-frame forms' rounding.
template <class Diff, class Visit>
void visit_joint_norms(Index first, Index last, const Diff& diff, const Visit& visit) {
  const Index J = kinematics::kH36mJoints;
  for (Index t = first; t < last; ++t) {
    for (Index j = 0; j < J; ++j) {
      double sq = 0.0;
      for (Index c = 0; c < 3; ++c) {
        const double d = diff(t, 3 * j + c);
        sq += d * d;
      }
      visit(t, std::sqrt(sq));
    }
  }
}

// Coordinates of one frame of joint positions.
constexpr Index kFrameWidth = 3 * kinematics::kH36mJoints;

// p(t+1) - p(t) of coordinate k, for t = 0 .. T-2.
auto step_of(const std::vector<double>& p) {
  return [&p](Index t, Index k) { return p[(t + 1) * kFrameWidth + k] - p[t * kFrameWidth + k]; };
}

// p(t+1) - 2 p(t) + p(t-1) of coordinate k, for t = 1 .. T-2.
auto second_difference_of(const std::vector<double>& p) {
  return [&p](Index t, Index k) {
    return p[(t + 1) * kFrameWidth + k] - 2.0 * p[t * kFrameWidth + k] +
           p[(t - 1) * kFrameWidth + k];
  };
}

// Mean per-joint norm of each frame's difference, scaled: out[t - first].
template <class Diff>
std::vector<double> per_frame_norms(Index first, Index last, const Diff& diff, double scale) {
  std::vector<double> out(static_cast<std::size_t>(last - first), 0.0);
  visit_joint_norms(first, last, diff, [&](Index t, double n) { out[t - first] += n; });
  for (double& v : out) v = v / static_cast<double>(kinematics::kH36mJoints) * scale;
  return out;
}

}  // namespace

double mean_joint_speed(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 2, ErrorKind::kInvalidArgument,
            "mean_joint_speed: needs 2 frames or more");
  const std::vector<double> p = positions(expmap);
  double sum = 0.0;
  visit_joint_norms(0, expmap.rows() - 1, step_of(p), [&](Index, double n) { sum += n; });
  return sum / static_cast<double>((expmap.rows() - 1) * kinematics::kH36mJoints) * fps;
}

std::vector<double> joint_speeds(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 2, ErrorKind::kInvalidArgument,
            "joint_speeds: needs 2 frames or more");
  const std::vector<double> p = positions(expmap);
  return per_frame_norms(0, expmap.rows() - 1, step_of(p), fps);
}

double mean_joint_acceleration(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 3, ErrorKind::kInvalidArgument,
            "mean_joint_acceleration: needs 3 frames or more");
  const std::vector<double> p = positions(expmap);
  double sum = 0.0;
  visit_joint_norms(1, expmap.rows() - 1, second_difference_of(p),
                    [&](Index, double n) { sum += n; });
  return sum / static_cast<double>((expmap.rows() - 2) * kinematics::kH36mJoints) * fps * fps;
}

std::vector<double> joint_accelerations(const Frames& expmap, double fps) {
  ERD_CHECK(expmap.rows() >= 3, ErrorKind::kInvalidArgument,
            "joint_accelerations: needs 3 frames or more");
  const std::vector<double> p = positions(expmap);
  return per_frame_norms(1, expmap.rows() - 1, second_difference_of(p), fps * fps);
}

std::vector<double> nearest_pose_distances(const Frames& query, const std::vector<Frames>& database,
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
  std::vector<double> out(static_cast<std::size_t>(query.rows()));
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
    out[static_cast<std::size_t>(t)] = best;
  }
  return out;
}

double nearest_pose_distance(const Frames& query, const std::vector<Frames>& database,
                             Index stride) {
  double total = 0.0;
  for (const double best : nearest_pose_distances(query, database, stride)) total += best;
  return total / static_cast<double>(query.rows());
}

}  // namespace erd::eval
