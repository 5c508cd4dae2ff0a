#include "erd/eval/video_scores.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/core/rng.h"

namespace erd::eval {

const std::vector<JointGroup>& video_joint_groups() {
  static const std::vector<JointGroup> g = {
      {"all", {}},         {"head", {0}},        {"shoulders", {2, 3}},
      {"elbows", {4, 5}},  {"wrists", {6, 7}},   {"hips", {8, 9}},
      {"knees", {10, 11}}, {"ankles", {12, 13}}, {"lower limbs", {8, 9, 10, 11, 12, 13}}};
  return g;
}

std::size_t video_joint_group(const std::string& name) {
  const auto& g = video_joint_groups();
  std::string names;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g[k].name == name) return k;
    names += (names.empty() ? "" : ", ") + g[k].name;
  }
  throw Error(ErrorKind::kInvalidArgument, "unknown joint group \"" + name + "\" (" + names + ")");
}

Index left_right_partner(Index slot) {
  ERD_CHECK(slot >= 0 && slot < 14, ErrorKind::kInvalidArgument, "video joint slot ", slot,
            " is not in 0..13");
  return slot < 2 ? -1 : (slot % 2 == 0 ? slot + 1 : slot - 1);
}

LimbOutcome limb_outcome(const Eigen::Vector2d& predicted, const Eigen::Vector2d& own,
                         const Eigen::Vector2d& partner, double normaliser, double radius) {
  if ((predicted - own).norm() <= radius * normaliser) return LimbOutcome::kCorrect;
  if ((predicted - partner).norm() <= radius * normaliser) return LimbOutcome::kConfused;
  return LimbOutcome::kNeither;
}

void LeftRightCounts::add(LimbOutcome o) {
  correct += o == LimbOutcome::kCorrect ? 1 : 0;
  confused += o == LimbOutcome::kConfused ? 1 : 0;
  neither += o == LimbOutcome::kNeither ? 1 : 0;
}

double LeftRightCounts::confused_share() const {
  return total() > 0 ? static_cast<double>(confused) / static_cast<double>(total()) : 0.0;
}

double LeftRightCounts::conditional_rate() const {
  const Index on_a_limb = correct + confused;
  return on_a_limb > 0 ? static_cast<double>(confused) / static_cast<double>(on_a_limb) : 0.0;
}

ClipHits::ClipHits(double radius)
    : radius_(radius),
      hits_(video_joint_groups().size()),
      joint_counts_(video_joint_groups().size()) {}

void ClipHits::next_clip() {
  for (auto& h : hits_) h.push_back(0.0);
  for (auto& j : joint_counts_) j.push_back(0.0);
  ++clips_;
}

void ClipHits::add(Index slot, const Eigen::Vector2d& predicted, const Eigen::Vector2d& truth,
                   double normaliser) {
  ERD_CHECK(clips_ > 0, ErrorKind::kInternal, "ClipHits::add before next_clip");
  const double hit = (predicted - truth).norm() <= radius_ * normaliser ? 1.0 : 0.0;
  const auto& groups = video_joint_groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& slots = groups[g].slots;
    if (!slots.empty() && std::find(slots.begin(), slots.end(), slot) == slots.end()) continue;
    hits_[g].back() += hit;
    joint_counts_[g].back() += 1.0;
  }
}

BootstrapInterval paired_bootstrap(const ClipHits& a, const ClipHits& b, std::size_t g,
                                   Index resamples, std::uint64_t seed, double level) {
  ERD_CHECK(a.clips() == b.clips() && a.clips() > 0 && a.joints(g) == b.joints(g),
            ErrorKind::kInvalidArgument, "paired bootstrap: the two methods scored ", a.clips(),
            " and ", b.clips(), " clips (they must score the same joints of the same clips)");
  ERD_CHECK(resamples >= 1 && level > 0.0 && level < 1.0, ErrorKind::kInvalidArgument,
            "paired bootstrap: ", resamples, " resamples at level ", level);
  const auto& ha = a.hits(g);
  const auto& hb = b.hits(g);
  const auto& n = a.joints(g);
  auto difference = [&](const std::vector<std::size_t>& pick) {
    double sa = 0.0, sb = 0.0, sn = 0.0;
    for (std::size_t c : pick) {
      sa += ha[c];
      sb += hb[c];
      sn += n[c];
    }
    return sn > 0 ? (sa - sb) / sn : 0.0;
  };
  const auto clips = static_cast<std::size_t>(a.clips());
  std::vector<std::size_t> pick(clips);
  for (std::size_t c = 0; c < clips; ++c) pick[c] = c;
  BootstrapInterval r;
  r.difference = difference(pick);
  Rng rng = Rng(seed).split("paired bootstrap");
  std::vector<double> draws;
  draws.reserve(static_cast<std::size_t>(resamples));
  Index not_above = 0;
  for (Index k = 0; k < resamples; ++k) {
    for (std::size_t c = 0; c < clips; ++c) pick[c] = static_cast<std::size_t>(rng.below(clips));
    draws.push_back(difference(pick));
    not_above += draws.back() <= 0.0 ? 1 : 0;
  }
  std::sort(draws.begin(), draws.end());
  // Percentile interval: the draws at (1 - level) / 2 and (1 + level) / 2, nearest rank.
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::clamp(
        std::lround(q * static_cast<double>(resamples - 1)), 0L, static_cast<long>(resamples - 1)));
    return draws[i];
  };
  r.low = at(0.5 * (1.0 - level));
  r.high = at(0.5 * (1.0 + level));
  r.p_not_above = static_cast<double>(not_above) / static_cast<double>(resamples);
  return r;
}

}  // namespace erd::eval
