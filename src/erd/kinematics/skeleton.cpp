#include "erd/kinematics/skeleton.h"

#include "erd/core/error.h"

namespace erd::kinematics {

Skeleton::Skeleton(std::vector<Joint> joints) : joints_(std::move(joints)) {
  for (Index j = 0; j < size(); ++j) {
    const Index parent = joints_[static_cast<std::size_t>(j)].parent;
    ERD_CHECK(parent < j && (parent >= 0 || j == 0), ErrorKind::kInvalidArgument,
              "Skeleton: joint ", j, " (", joints_[static_cast<std::size_t>(j)].name,
              ") has parent ", parent, "; expected a parent index in [0, ", j, ")",
              j == 0 ? " or -1 for the root" : "");
  }
}

std::optional<Index> Skeleton::find(std::string_view name) const {
  for (Index j = 0; j < size(); ++j) {
    if (joints_[static_cast<std::size_t>(j)].name == name) return j;
  }
  return std::nullopt;
}

const Skeleton& h36m_skeleton() {
  // Parents and offsets from the reference FK (docs/spec/protocol.md 8.1); names are the H3.6M
  // angle-skeleton names; sides follow the names (right = 1-5, 24-31; left = 6-10, 16-23).
  using S = Side;
  static const Skeleton skeleton({
      {"Hips", -1, {0.0, 0.0, 0.0}, S::kCentre},
      {"RightUpLeg", 0, {-132.948591, 0.0, 0.0}, S::kRight},
      {"RightLeg", 1, {0.0, -442.894612, 0.0}, S::kRight},
      {"RightFoot", 2, {0.0, -454.206447, 0.0}, S::kRight},
      {"RightToeBase", 3, {0.0, 0.0, 162.767078}, S::kRight},
      {"RightToeEnd", 4, {0.0, 0.0, 74.999437}, S::kRight},
      {"LeftUpLeg", 0, {132.948826, 0.0, 0.0}, S::kLeft},
      {"LeftLeg", 6, {0.0, -442.894413, 0.0}, S::kLeft},
      {"LeftFoot", 7, {0.0, -454.206590, 0.0}, S::kLeft},
      {"LeftToeBase", 8, {0.0, 0.0, 162.767426}, S::kLeft},
      {"LeftToeEnd", 9, {0.0, 0.0, 74.999948}, S::kLeft},
      {"Spine", 0, {0.0, 0.100000, 0.0}, S::kCentre},
      {"Spine1", 11, {0.0, 233.383263, 0.0}, S::kCentre},
      {"Neck", 12, {0.0, 257.077681, 0.0}, S::kCentre},
      {"Head", 13, {0.0, 121.134938, 0.0}, S::kCentre},
      {"HeadEnd", 14, {0.0, 115.002227, 0.0}, S::kCentre},
      {"LeftShoulder", 12, {0.0, 257.077681, 0.0}, S::kLeft},
      {"LeftArm", 16, {0.0, 151.034226, 0.0}, S::kLeft},
      {"LeftForeArm", 17, {0.0, 278.882773, 0.0}, S::kLeft},
      {"LeftHand", 18, {0.0, 251.733451, 0.0}, S::kLeft},
      {"LeftHandThumb", 19, {0.0, 0.0, 0.0}, S::kLeft},
      {"LeftThumbEnd", 20, {0.0, 0.0, 99.999627}, S::kLeft},
      {"L_Wrist_End", 19, {0.0, 100.000188, 0.0}, S::kLeft},
      {"LeftWristEnd", 22, {0.0, 0.0, 0.0}, S::kLeft},
      {"RightShoulder", 12, {0.0, 257.077681, 0.0}, S::kRight},
      {"RightArm", 24, {0.0, 151.031437, 0.0}, S::kRight},
      {"RightForeArm", 25, {0.0, 278.892924, 0.0}, S::kRight},
      {"RightHand", 26, {0.0, 251.728680, 0.0}, S::kRight},
      {"RightHandThumb", 27, {0.0, 0.0, 0.0}, S::kRight},
      {"RightThumbEnd", 28, {0.0, 0.0, 99.999888}, S::kRight},
      {"R_Wrist_End", 27, {0.0, 137.499922, 0.0}, S::kRight},
      {"RightWristEnd", 30, {0.0, 0.0, 0.0}, S::kRight},
  });
  return skeleton;
}

}  // namespace erd::kinematics
