#include "erd/io/bvh_motion.h"

#include <cctype>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "erd/core/error.h"
#include "erd/kinematics/rotation.h"

namespace erd::io {
namespace {

kinematics::Side side_of(const std::string& name) {
  std::string n;
  for (char c : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool left =
      n.find("left") != std::string::npos || n.rfind("l_", 0) == 0 ||
      (name.size() > 1 && name[0] == 'L' && std::isupper(static_cast<unsigned char>(name[1])));
  const bool right =
      n.find("right") != std::string::npos || n.rfind("r_", 0) == 0 ||
      (name.size() > 1 && name[0] == 'R' && std::isupper(static_cast<unsigned char>(name[1])));
  return left ? kinematics::Side::kLeft
              : (right ? kinematics::Side::kRight : kinematics::Side::kCentre);
}

// Absolute pose of one file frame: every node's local rotation (column convention) as a
// quaternion and the root position.
struct Pose {
  std::vector<Eigen::Quaterniond> rotation;
  Eigen::Vector3d root;
};

Pose pose_at(const Bvh& bvh, Index frame, double scale) {
  Pose p;
  p.root = bvh.nodes[0].offset * scale;
  bool positioned = false;
  for (const BvhNode& node : bvh.nodes) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (std::size_t c = 0; c < node.channels.size(); ++c) {
      const double v = bvh.value(frame, node.first_value + static_cast<Index>(c));
      const auto ch = node.channels[c];
      if (ch == BvhChannel::kXposition || ch == BvhChannel::kYposition ||
          ch == BvhChannel::kZposition) {
        if (node.parent >= 0) continue;  // bone stretching is not representable; offsets are kept
        if (!positioned) p.root.setZero();
        positioned = true;
        p.root[static_cast<int>(ch)] = v * scale;
      } else {
        const int axis = ch == BvhChannel::kXrotation ? 0 : (ch == BvhChannel::kYrotation ? 1 : 2);
        q = q * Eigen::Quaterniond(
                    Eigen::AngleAxisd(v * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis)));
      }
    }
    p.rotation.push_back(q.normalized());
  }
  return p;
}

Pose interpolate(const Pose& a, const Pose& b, double w) {
  Pose p;
  p.root = (1.0 - w) * a.root + w * b.root;
  for (std::size_t j = 0; j < a.rotation.size(); ++j) {
    Eigen::Quaterniond qb = b.rotation[j];
    if (a.rotation[j].dot(qb) < 0) qb.coeffs() = -qb.coeffs();  // the shorter arc
    p.rotation.push_back(a.rotation[j].slerp(w, qb).normalized());
  }
  return p;
}

}  // namespace

BvhMotion bvh_to_motion(const Bvh& bvh, const BvhImportOptions& options) {
  ERD_CHECK(!bvh.nodes.empty() && bvh.frames >= 1, ErrorKind::kInvalidArgument,
            "BVH import: empty file");
  ERD_CHECK(options.scale > 0 && options.fps >= 0, ErrorKind::kInvalidArgument,
            "BVH import: bad scale or rate");
  std::vector<kinematics::Joint> joints;
  for (const BvhNode& n : bvh.nodes) {
    const std::string name =
        n.end_site ? bvh.nodes[static_cast<std::size_t>(n.parent)].name + "_End" : n.name;
    joints.push_back({name, n.parent, n.offset * options.scale, side_of(name)});
  }
  // The root's place is its position channels (docs/spec/formats.md 2.2).
  joints[0].offset.setZero();
  // The file's rate, snapped to an integer when 1/T is within 1e-3 of one (0.0083333 -> 120).
  double src_fps = 1.0 / bvh.frame_time;
  if (std::abs(src_fps - std::round(src_fps)) < 1e-3) src_fps = std::round(src_fps);
  const double fps = options.fps > 0 ? options.fps : src_fps;

  std::vector<Pose> poses;
  const Index count =
      static_cast<Index>(std::floor(static_cast<double>(bvh.frames - 1) * fps / src_fps + 1e-9)) +
      1;
  for (Index k = 0; k < count; ++k) {
    const double u = static_cast<double>(k) * src_fps / fps;
    Index i = static_cast<Index>(std::floor(u + 1e-9));
    double w = u - static_cast<double>(i);
    if (i >= bvh.frames - 1) {
      i = std::max<Index>(0, bvh.frames - 2);
      w = bvh.frames > 1 ? u - static_cast<double>(i) : 0.0;
    }
    if (w < 1e-9 || bvh.frames == 1) {
      poses.push_back(pose_at(bvh, i, options.scale));
    } else {
      poses.push_back(
          interpolate(pose_at(bvh, i, options.scale), pose_at(bvh, i + 1, options.scale), w));
    }
  }

  const Index nodes = static_cast<Index>(bvh.nodes.size());
  Frames out(count, 3 + 3 * nodes);
  for (Index t = 0; t < count; ++t) {
    const Pose& p = poses[t];
    const Eigen::Matrix3d M = p.rotation[0].toRotationMatrix();
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    if (t > 0) {
      // Increments of docs/spec/formats.md 4.3 (a):
      // d = M_{t-1}^T (p_t - p_{t-1}), Rod(r) = M_t^T M_{t-1}.
      const Eigen::Matrix3d Mp = poses[t - 1].rotation[0].toRotationMatrix();
      d = Mp.transpose() * (p.root - poses[t - 1].root);
      r = kinematics::rotmat_to_expmap(M.transpose() * Mp);
    }
    for (int c = 0; c < 3; ++c) {
      out(t, c) = static_cast<float>(d[c]);
      out(t, 3 + c) = static_cast<float>(r[c]);
    }
    for (Index j = 1; j < nodes; ++j) {
      // Row convention: r = log(M^T), the inverse rotation of the column-convention M.
      const Eigen::Vector3d e = kinematics::quat_to_expmap(p.rotation[j].conjugate());
      for (int c = 0; c < 3; ++c) out(t, 3 * j + 3 + c) = static_cast<float>(e[c]);
    }
  }
  return {kinematics::Skeleton(std::move(joints)), std::move(out), fps};
}

}  // namespace erd::io
