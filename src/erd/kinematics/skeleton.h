// File: kinematics/skeleton.h
//
// A kinematic tree: joint names, parents (each parent index smaller than its child, so one
// pass in index order is a traversal), rest-pose bone offsets in millimetres and a
// left/right/centre label per joint. h36m_skeleton() is the 32-joint Human3.6M angle
// skeleton of the exp-map release (docs/spec/protocol.md 8.1); rendering, BVH and video code use
// this one table for names and sides.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"

namespace erd::kinematics {

enum class Side { kCentre, kLeft, kRight };

struct Joint {
  std::string name;
  Index parent;            // -1 for the root
  Eigen::Vector3d offset;  // bone vector parent -> joint in the rest pose, mm
  Side side;
};

class Skeleton {
 public:
  explicit Skeleton(std::vector<Joint> joints);  // checks the parent order

  Index size() const { return static_cast<Index>(joints_.size()); }
  const Joint& joint(Index j) const { return joints_[static_cast<std::size_t>(j)]; }
  const std::vector<Joint>& joints() const { return joints_; }
  std::optional<Index> find(std::string_view name) const;

 private:
  std::vector<Joint> joints_;
};

// The Human3.6M exp-map skeleton: 32 joints, +y up, the body facing +z in the rest pose,
// so the body's right is -x (joint 1, RightUpLeg, sits at x = -132.9 mm).
const Skeleton& h36m_skeleton();

// Human3.6M frame layout (docs/spec/protocol.md 1.2): dims 0-2 root translation increment, and the
// exp map of joint j in dims 3j+3 .. 3j+5 (joint 0's is the root rotation increment).
inline constexpr Index kH36mDims = 99;
inline constexpr Index kH36mJoints = 32;
constexpr Index h36m_rotation_dim(Index joint) { return 3 * joint + 3; }

}  // namespace erd::kinematics
