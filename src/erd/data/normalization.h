// File: data/normalization.h
//
// Per-dimension normalisation statistics (protocol.md 1.5): mean and population standard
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

// [T, D] -> [T, used]: (x - mean) / std on the used dims.
Frames normalize(const Frames& frames, const NormStats& stats);
// [T, used] -> [T, D]: ignored dims come back as the training mean (0 on Human3.6M).
Frames unnormalize(const Frames& normalized, const NormStats& stats);

}  // namespace erd::data
