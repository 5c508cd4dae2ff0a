// File: eval/pck.h
//
// The percentage of correct keypoints of the video tasks (ERD paper section 4.2, docs/spec/video.md
// 1.5 and 6): a joint is correct when its predicted location lies within r times the
// normaliser (the 2-D distance between the left hip and the right shoulder in the frame
// scored) of the truth; the curve sweeps r. Accumulated joint by joint, then read as a
// curve over radii, for all joints or one group.
//
//   PckAccumulator acc;
//   acc.add(slot, predicted_px, truth_px, normaliser);
//   std::vector<double> curve = acc.curve(pck_radii());   // fractions in [0, 1]
#pragma once

#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"

namespace erd::eval {

// 0, 0.01, ..., 0.5 (docs/spec/video.md 6).
std::vector<double> pck_radii();

class PckAccumulator {
 public:
  explicit PckAccumulator(Index slots = 14) : errors_(static_cast<std::size_t>(slots)) {}
  // slot: the joint's index in its list (video::kVideoJoints); normaliser > 0.
  void add(Index slot, const Eigen::Vector2d& predicted, const Eigen::Vector2d& truth,
           double normaliser);
  // Fraction of the joints of `slots` (all when empty) within each radius.
  std::vector<double> curve(const std::vector<double>& radii,
                            const std::vector<Index>& slots = {}) const;
  Index count() const;

 private:
  std::vector<std::vector<double>> errors_;  // normalised distances per slot
};

}  // namespace erd::eval
