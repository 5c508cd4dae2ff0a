#include "erd/video/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "erd/core/error.h"
#include "erd/core/rng.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/kinematics/skeleton.h"

namespace erd::video {
namespace {

constexpr Index kFootPoints[] = {3, 4, 5, 8, 9, 10};  // ankles, toe bases, toe ends
constexpr double kDeg = std::numbers::pi / 180.0;

double percentile(std::vector<double> v, double q) {
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Per sampled frame, the lowest foot point along u.
std::vector<double> lowest_feet(const std::vector<std::vector<Eigen::Vector3d>>& sample,
                                const Eigen::Vector3d& u) {
  std::vector<double> out;
  out.reserve(sample.size());
  for (const auto& p : sample) {
    double low = std::numeric_limits<double>::infinity();
    for (Index j : kFootPoints) low = std::min(low, u.dot(p[static_cast<std::size_t>(j)]));
    out.push_back(low);
  }
  return out;
}

// The spread between the 5th and 40th percentiles of the lowest foot point: small when at
// least 40 % of frames have a foot on a floor perpendicular to u (video.md 2.4 step 2).
double floor_cost(const std::vector<std::vector<Eigen::Vector3d>>& sample, const Eigen::Vector3d& u) {
  const std::vector<double> low = lowest_feet(sample, u);
  return percentile(low, 0.40) - percentile(low, 0.05);
}

// A unit vector at angle `tilt` from m, at azimuth `azimuth` around it.
Eigen::Vector3d around(const Eigen::Vector3d& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double tilt, double azimuth) {
  return (std::cos(tilt) * m + std::sin(tilt) * (std::cos(azimuth) * a + std::sin(azimuth) * b))
      .normalized();
}

}  // namespace

WorldMotion place_in_world(const Frames& raw, std::uint64_t seed, double foot_radius) {
  ERD_CHECK(raw.cols() == kinematics::kH36mDims && raw.rows() >= 2, ErrorKind::kShape,
            "place_in_world: needs [T >= 2, 99] exp-map frames, got ", raw.rows(), "x",
            raw.cols());
  const auto& skeleton = kinematics::h36m_skeleton();
  const Frames fk = kinematics::global_joint_positions(skeleton, raw);
  const Index T = raw.rows(), J = skeleton.size();
  std::vector<std::vector<Eigen::Vector3d>> joints(static_cast<std::size_t>(T));
  for (Index t = 0; t < T; ++t) {
    auto& p = joints[static_cast<std::size_t>(t)];
    p.resize(static_cast<std::size_t>(J));
    for (Index j = 0; j < J; ++j) p[static_cast<std::size_t>(j)] = {fk(t, 3 * j), fk(t, 3 * j + 1), fk(t, 3 * j + 2)};
  }
  // Every 10th frame is enough for the fit (video.md 2.4 step 1).
  std::vector<std::vector<Eigen::Vector3d>> sample;
  Eigen::Vector3d spine = Eigen::Vector3d::Zero();
  for (Index t = 0; t < T; t += 10) {
    sample.push_back(joints[static_cast<std::size_t>(t)]);
    spine += sample.back()[13] - sample.back()[0];
  }
  const Eigen::Vector3d m = spine.normalized();
  const Eigen::Vector3d a = m.unitOrthogonal(), b = m.cross(a);
  // Candidates within 35 degrees of the mean spine on a ~0.5 degree grid; among those within
  // 3 mm of the best cost, the one closest to the spine (this settles static sequences).
  struct Candidate {
    Eigen::Vector3d u;
    double tilt, cost;
  };
  std::vector<Candidate> candidates;
  for (double tilt = 0.0; tilt <= 35.0 + 1e-9; tilt += 0.5) {
    const int steps = tilt == 0.0 ? 1 : static_cast<int>(std::ceil(360.0 * std::sin(tilt * kDeg) / 0.5));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d u = around(m, a, b, tilt * kDeg, 2.0 * std::numbers::pi * k / steps);
      candidates.push_back({u, tilt, floor_cost(sample, u)});
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : candidates) best = std::min(best, c.cost);
  const Candidate* chosen = nullptr;
  for (const auto& c : candidates) {
    if (c.cost <= best + 3.0 && (chosen == nullptr || c.tilt < chosen->tilt)) chosen = &c;
  }
  // Refine around the choice on a 0.1 degree grid (within its 0.5 degree cell).
  Eigen::Vector3d up = chosen->u;
  double up_cost = chosen->cost;
  const Eigen::Vector3d ua = up.unitOrthogonal(), ub = up.cross(ua);
  for (double tilt = 0.1; tilt <= 0.5 + 1e-9; tilt += 0.1) {
    for (int k = 0; k < 16; ++k) {
      const Eigen::Vector3d u = around(chosen->u, ua, ub, tilt * kDeg, 2.0 * std::numbers::pi * k / 16);
      const double cost = floor_cost(sample, u);
      if (cost < up_cost - 1e-9) {
        up = u;
        up_cost = cost;
      }
    }
  }
  WorldMotion out;
  out.up_fk = up;
  out.floor_cost = up_cost;
  Rng rng = Rng(seed).split("world-yaw");
  out.yaw = 2.0 * std::numbers::pi * rng.uniform();
  const Eigen::Matrix3d level =
      Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(out.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * level;
  const double floor = percentile(lowest_feet(sample, up), 0.05);
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto& p : joints) {
    for (auto& q : p) q = R * q;
    xmin = std::min(xmin, p[0].x());
    xmax = std::max(xmax, p[0].x());
    ymin = std::min(ymin, p[0].y());
    ymax = std::max(ymax, p[0].y());
  }
  const Eigen::Vector3d shift(-(xmin + xmax) / 2.0, -(ymin + ymax) / 2.0, foot_radius - floor);
  for (auto& p : joints)
    for (auto& q : p) q += shift;
  out.joints = std::move(joints);
  return out;
}

}  // namespace erd::video
