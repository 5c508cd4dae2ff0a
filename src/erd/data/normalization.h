// File: data/normalization.h
//
// Per-dimension normalisation statistics (docs/spec/protocol.md 1.5): mean and population standard
// deviation over all given frames (the reference uses all raw 50 fps training frames),
// accumulated in double. Dims with std < 1e-4 (strict) are "ignored": their std becomes 1
// and they are left out of a model's input and output. On Human3.6M with the standard
// training subjects this gives 54 used and 45 ignored dims.
#pragma once

#include <span>
#include <vector>

#include "erd/core/frames.h"

namespace erd::data {

inline constexpr double kMinStd = 1e-4;

struct NormStats {
  std::vector<double> mean;  // [D]
  std::vector<double> std;   // [D], 1.0 for ignored dims
  std::vector<Index> used;   // dims with population std >= kMinStd, ascending
  std::vector<Index> ignored;
};

NormStats compute_norm_stats(std::span<const Frames* const> sequences, double min_std = kMinStd);

// The statistics from per-dimension means and population standard deviations: dims with
// std < min_std are ignored and get std 1.
NormStats norm_stats_from(std::vector<double> mean, const std::vector<double>& std,
                          double min_std = kMinStd);

// Means and population variances accumulated one sequence at a time, for data sets
// streamed from disk: each sequence in two passes (about its own mean), merged into the
// total with Chan, Golub and LeVeque's pairwise update, all in double. Agrees with
// compute_norm_stats to rounding (tested), without holding the sequences.
class RunningMoments {
 public:
  void add(const Frames& frames);  // kShape when the dims differ from the first sequence's
  Index count() const { return count_; }
  const std::vector<double>& mean() const { return mean_; }
  std::vector<double> std() const;  // population
  NormStats stats(double min_std = kMinStd) const { return norm_stats_from(mean_, std(), min_std); }

 private:
  Index count_ = 0;
  std::vector<double> mean_, m2_;  // m2: sum of squared deviations from the mean
};

// [T, D] -> [T, used]: (x - mean) / std on the used dims.
Frames normalize(const Frames& frames, const NormStats& stats);
// [T, used] -> [T, D]: ignored dims come back as the training mean (0 on Human3.6M).
Frames unnormalize(const Frames& normalized, const NormStats& stats);

}  // namespace erd::data
