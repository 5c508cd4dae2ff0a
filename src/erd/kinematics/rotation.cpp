#include "erd/kinematics/rotation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace erd::kinematics {
namespace {

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a) {
  Eigen::Matrix3d k;
  k << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return k;
}

// Axis index permutation of an order: R = R_axes[0] * R_axes[1] * R_axes[2].
std::array<int, 3> axes_of(EulerOrder order) {
  switch (order) {
    case EulerOrder::kXyz:
      return {0, 1, 2};
    case EulerOrder::kXzy:
      return {0, 2, 1};
    case EulerOrder::kYxz:
      return {1, 0, 2};
    case EulerOrder::kYzx:
      return {1, 2, 0};
    case EulerOrder::kZxy:
      return {2, 0, 1};
    case EulerOrder::kZyx:
      return {2, 1, 0};
  }
  return {0, 1, 2};
}

}  // namespace

Eigen::Matrix3d expmap_to_rotmat(const Eigen::Vector3d& r) {
  const double theta2 = r.squaredNorm();
  const double theta = std::sqrt(theta2);
  // R = I + (sin t / t) K + ((1 - cos t) / t^2) K^2 with K the cross matrix of r itself;
  // below 1e-4 rad the series (error < theta^6/5040) replaces the cancelling quotients.
  double a;
  double b;
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  const Eigen::Matrix3d k = cross_matrix(r);
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

Eigen::Quaterniond expmap_to_quat(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  // sin(t/2)/t, with its series near 0.
  const double s = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(theta / 2) / theta;
  return Eigen::Quaterniond(std::cos(theta / 2), s * r.x(), s * r.y(), s * r.z());
}

Eigen::Vector3d quat_to_expmap(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // pick the half-angle in [0, pi/2]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  // theta = 2 atan2(|v|, w) is accurate everywhere, unlike acos(w) near 0 or asin near pi.
  const double theta = 2.0 * std::atan2(s, q.w());
  const double scale = s < 1e-12 ? 2.0 / q.w() : theta / s;  // theta/s -> 2/w as s -> 0
  return scale * v;
}

Eigen::Vector3d rotmat_to_expmap(const Eigen::Matrix3d& R) {
  // Eigen's matrix-to-quaternion uses Shepperd's method (largest diagonal pivot), which is
  // stable for every angle including pi.
  return quat_to_expmap(Eigen::Quaterniond(R));
}

std::string_view euler_order_name(EulerOrder order) {
  switch (order) {
    case EulerOrder::kXyz:
      return "XYZ";
    case EulerOrder::kXzy:
      return "XZY";
    case EulerOrder::kYxz:
      return "YXZ";
    case EulerOrder::kYzx:
      return "YZX";
    case EulerOrder::kZxy:
      return "ZXY";
    case EulerOrder::kZyx:
      return "ZYX";
  }
  return "?";
}

Eigen::Matrix3d euler_to_rotmat(const Eigen::Vector3d& angles, EulerOrder order) {
  const auto ax = axes_of(order);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int n = 0; n < 3; ++n) {
    R = R * Eigen::AngleAxisd(angles[n], Eigen::Vector3d::Unit(ax[n])).toRotationMatrix();
  }
  return R;
}

Eigen::Vector3d rotmat_to_euler(const Eigen::Matrix3d& R, EulerOrder order) {
  const auto [i, j, k] = axes_of(order);
  // +1 for cyclic orders (XYZ, YZX, ZXY), -1 for the others; it fixes the signs below.
  const double sign = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = sign * R(i, k);
  const double cos_b = std::hypot(R(i, i), R(i, j));
  const double b = std::atan2(sin_b, cos_b);  // accurate near +-pi/2, unlike asin
  double a;
  double c;
  if (cos_b > 1e-10) {
    a = std::atan2(-sign * R(j, k), R(k, k));
    c = std::atan2(-sign * R(i, j), R(i, i));
  } else {
    c = 0.0;
    a = std::atan2(sign * R(k, j), R(j, j));
  }
  return {a, b, c};
}

Eigen::Matrix3d expmap_to_rotmat_protocol(const Eigen::Vector3d& r) {
  const double theta = r.norm();
  const Eigen::Vector3d axis = r / (theta + kProtocolEps);
  const Eigen::Matrix3d k = cross_matrix(axis);
  return Eigen::Matrix3d::Identity() + std::sin(theta) * k + (1.0 - std::cos(theta)) * (k * k);
}

Eigen::Vector3d rotmat_to_euler_protocol(const Eigen::Matrix3d& R) {
  double e1;
  double e2;
  double e3;
  if (R(0, 2) == 1.0 || R(0, 2) == -1.0) {
    e3 = 0.0;
    const double delta = std::atan2(R(0, 1), R(0, 2));
    if (R(0, 2) == -1.0) {
      e2 = std::numbers::pi / 2;
      e1 = e3 + delta;
    } else {
      e2 = -std::numbers::pi / 2;
      e1 = -e3 + delta;
    }
  } else {
    e2 = -std::asin(R(0, 2));
    const double c = std::cos(e2);
    e1 = std::atan2(R(1, 2) / c, R(2, 2) / c);
    e3 = std::atan2(R(0, 1) / c, R(0, 0) / c);
  }
  return {e1, e2, e3};
}

}  // namespace erd::kinematics
