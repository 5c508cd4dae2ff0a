// File: eval/video_scores.h
//
// What `erd video-eval` counts beyond the PCK curves of eval/pck.h (ERD paper section 4.2,
// Figures 4-6; issue 42): the joint groups of the figures, the left/right confusions of
// Figure 5 with the rate conditional on landing on a limb, and paired bootstrap intervals for
// the difference of two methods scored on the same clips.
//
// Slots are positions in video::kVideoJoints: 0 head, 1 neck, then left/right pairs
// (2, 3) shoulders, (4, 5) elbows, (6, 7) wrists, (8, 9) hips, (10, 11) knees, (12, 13) ankles.
//
//   MethodScore pf, erd;                        // one per method, fed the same joints
//   pf.next_clip(); pf.add(slot, predicted, truth, normaliser); ...
//   BootstrapInterval d = paired_bootstrap(erd.clips, pf.clips, kLowerLimbs, 2000, 1);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"
#include "erd/eval/pck.h"

namespace erd::eval {

struct JointGroup {
  std::string name;
  std::vector<Index> slots;  // empty: all 14
};
// all, head, shoulders, elbows, wrists, hips, knees, ankles, lower limbs (hips, knees, ankles:
// the joints the paper's forecasting claim is about).
const std::vector<JointGroup>& video_joint_groups();
// The index in video_joint_groups() of a group by name; kInvalidArgument naming the choices.
std::size_t video_joint_group(const std::string& name);

// Figure 5. The other side's slot of a limb joint; -1 for the head and the neck.
Index left_right_partner(Index slot);
enum class LimbOutcome {
  kCorrect,   // within the radius of its own truth
  kConfused,  // within the radius of the other side's same joint, and not of its own
  kNeither,   // on neither limb
};
LimbOutcome limb_outcome(const Eigen::Vector2d& predicted, const Eigen::Vector2d& own,
                         const Eigen::Vector2d& partner, double normaliser, double radius = 0.2);

struct LeftRightCounts {
  Index correct = 0, confused = 0, neither = 0;
  void add(LimbOutcome o);
  Index total() const { return correct + confused + neither; }
  double confused_share() const;  // confused / all limb joints
  // confused / (correct + confused): of the limb joints that land on a limb, the share on the
  // wrong side. A method can lower confused_share by landing on neither limb more often; this
  // rate it cannot.
  double conditional_rate() const;
};

// Per-clip hits at one radius, for each joint group: the unit a paired bootstrap resamples.
class ClipHits {
 public:
  explicit ClipHits(double radius = 0.2);
  void next_clip();  // the joints added from now on belong to a new clip
  void add(Index slot, const Eigen::Vector2d& predicted, const Eigen::Vector2d& truth,
           double normaliser);
  Index clips() const { return clips_; }
  // Per clip: joints within the radius, and joints scored, of group g (video_joint_groups()).
  const std::vector<double>& hits(std::size_t g) const { return hits_.at(g); }
  const std::vector<double>& joints(std::size_t g) const { return joint_counts_.at(g); }

 private:
  double radius_;
  std::vector<std::vector<double>> hits_, joint_counts_;  // [group][clip]
  Index clips_ = 0;
};

// A method's PCK curve and its per-clip hits at 0.2, fed together.
struct MethodScore {
  PckAccumulator pck;
  ClipHits clips;
  void next_clip() { clips.next_clip(); }
  void add(Index slot, const Eigen::Vector2d& predicted, const Eigen::Vector2d& truth,
           double normaliser) {
    pck.add(slot, predicted, truth, normaliser);
    clips.add(slot, predicted, truth, normaliser);
  }
};

// The PCK of a minus that of b (fractions) over group g, and its percentile interval from
// `resamples` draws of the clips with replacement, the same clips for both (paired); both
// must have scored the same joints of the same clips. p_not_above: the share of draws where
// the difference is <= 0.
struct BootstrapInterval {
  double difference = 0.0, low = 0.0, high = 0.0, p_not_above = 0.0;
};
BootstrapInterval paired_bootstrap(const ClipHits& a, const ClipHits& b, std::size_t g,
                                   Index resamples, std::uint64_t seed, double level = 0.95);

}  // namespace erd::eval
