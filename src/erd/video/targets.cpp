#include "erd/video/targets.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/core/rng.h"

namespace erd::video {

PersonBox person_box(const std::vector<Eigen::Vector2d>& joints) {
  ERD_CHECK(!joints.empty(), ErrorKind::kInvalidArgument, "person_box: no joints");
  Eigen::Vector2d lo = joints.front(), hi = joints.front();
  for (const auto& p : joints) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double side = 1.15 * std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const Eigen::Vector2d c = (lo + hi) / 2;
  return {c.x() - side / 2, c.y() - side / 2, side};
}

PersonBox person_box(const std::vector<Eigen::Vector3d>& pose, const Camera& camera) {
  ERD_CHECK(pose.size() == 32, ErrorKind::kShape, "person_box: ", pose.size(),
            " joints, expected 32");
  std::vector<Eigen::Vector2d> joints;
  for (Index j : kVideoJoints) joints.push_back(camera.project(pose[static_cast<std::size_t>(j)]));
  return person_box(joints);
}

PersonBox tracker_box(const std::vector<std::vector<Eigen::Vector3d>>& poses, Index frame,
                      Index step, const Camera& camera, std::uint64_t stream,
                      const TrackerModel& model) {
  ERD_CHECK(frame >= 0 && frame < static_cast<Index>(poses.size()) && step >= 1,
            ErrorKind::kInvalidArgument, "tracker_box: frame ", frame, " of ", poses.size(),
            ", step ", step);
  ERD_CHECK(model.lag > 0 && model.drift_steps > 0, ErrorKind::kInvalidArgument,
            "tracker_box: lag and drift_steps must be positive");
  // Weights below 1 % of the first are dropped: 5 time constants back.
  const Index reach = static_cast<Index>(std::ceil(5.0 * std::max(model.lag, model.drift_steps)));
  const Index now = frame / step;  // the tracker's step, the key of its noise
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double side = 0, lag_sum = 0, drift_sq = 0;
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();  // centre x, y, log side
  for (Index k = 0; k <= reach && frame - k * step >= 0; ++k) {
    const double w = std::exp(-static_cast<double>(k) / model.lag);
    if (w >= 0.01) {
      const PersonBox b = person_box(poses[static_cast<std::size_t>(frame - k * step)], camera);
      centre += w * b.centre();
      side += w * b.side;
      lag_sum += w;
    }
    const double v = std::exp(-static_cast<double>(k) / model.drift_steps);
    Rng rng(stream, static_cast<std::uint64_t>(now - k));
    drift += v * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    drift_sq += v * v;
  }
  centre /= lag_sum;
  side /= lag_sum;
  drift /= std::sqrt(drift_sq);  // unit variance whatever the window
  Rng white(stream ^ 0x6a09e667f3bcc909ULL, static_cast<std::uint64_t>(now));
  const Eigen::Vector2d jitter(white.normal(), white.normal());
  const Eigen::Vector2d c = centre + side * (model.drift * drift.head<2>() + model.jitter * jitter);
  const double s = side * std::exp(model.drift * drift.z());
  return {c.x() - s / 2, c.y() - s / 2, s};
}

std::uint64_t tracker_stream(std::uint64_t seed, const std::string& sequence, int camera) {
  Rng rng = Rng(seed).split("tracker/" + sequence + "/" + std::to_string(camera));
  return (static_cast<std::uint64_t>(rng.next32()) << 32) | rng.next32();
}

PersonBox crop_of(const PersonBox& box) {
  const double side = box.side * 4.0 / 3.0;
  const Eigen::Vector2d c = box.centre();
  return {c.x() - side / 2, c.y() - side / 2, side};
}

Eigen::Vector2d to_grid(const Eigen::Vector2d& p, const PersonBox& box, Index n) {
  return (p - Eigen::Vector2d(box.x0, box.y0)) / box.side * static_cast<double>(n);
}

std::vector<float> heat_maps(const std::vector<Eigen::Vector2d>& joints, const PersonBox& box,
                             Index n, double sigma) {
  ERD_CHECK(n >= 1 && sigma > 0 && box.side > 0, ErrorKind::kInvalidArgument,
            "heat_maps: need n >= 1, sigma > 0 and a box");
  std::vector<float> out(joints.size() * static_cast<std::size_t>(n * n));
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const Eigen::Vector2d g = to_grid(joints[k], box, n);
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j < n; ++j) {
        const double dx = static_cast<double>(j) + 0.5 - g.x(),
                     dy = static_cast<double>(i) + 0.5 - g.y();
        out[k * static_cast<std::size_t>(n * n) + static_cast<std::size_t>(i * n + j)] =
            static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)));
      }
    }
  }
  return out;
}

Eigen::Vector2d clamp_to_box(const Eigen::Vector2d& p, const PersonBox& box) {
  return {std::clamp(p.x(), box.x0, box.x0 + box.side),
          std::clamp(p.y(), box.y0, box.y0 + box.side)};
}

Eigen::Vector2d cell_pixel(Index cell, Index n, const PersonBox& box) {
  const double side = box.side / static_cast<double>(n);
  return {box.x0 + (static_cast<double>(cell % n) + 0.5) * side,
          box.y0 + (static_cast<double>(cell / n) + 0.5) * side};
}

Eigen::Vector2d map_argmax(const float* map, Index n, const PersonBox& box) {
  return cell_pixel(std::max_element(map, map + n * n) - map, n, box);
}

Eigen::Vector2d cell_centre(const Eigen::Vector2d& p, const PersonBox& box, Index n) {
  const Eigen::Vector2d g = to_grid(p, box, n);
  const auto clamp = [n](double v) {
    return std::clamp<double>(std::floor(v), 0.0, static_cast<double>(n - 1)) + 0.5;
  };
  const double cell = box.side / static_cast<double>(n);
  return {box.x0 + clamp(g.x()) * cell, box.y0 + clamp(g.y()) * cell};
}

bool joint_visible(const std::vector<double>& depth, Index size, const Eigen::Vector2d& pixel,
                   double joint_depth, Index skeleton_joint, double body_scale) {
  const auto x = static_cast<Index>(std::floor(pixel.x())),
             y = static_cast<Index>(std::floor(pixel.y()));
  if (x < 0 || y < 0 || x >= size || y >= size) return true;  // outside the crop: nothing hides it
  // The local body radius around the joint: hips, shoulders and neck sit inside the torso.
  double tau = 50;
  switch (skeleton_joint) {
    case 1:
    case 6:
    case 13:
    case 17:
    case 25:
      tau = 140;
      break;
    case 15:
      tau = 95;
      break;
    case 2:
    case 7:
    case 18:
    case 26:
      tau = 65;
      break;
    default:
      break;
  }
  return depth[static_cast<std::size_t>(y * size + x)] >= joint_depth - tau * body_scale - 20.0;
}

}  // namespace erd::video
