// File: nn/lane_sum.h
//
// A sum the compiler can vectorise. A single running sum is a serial chain of dependent adds
// that the vectoriser may not reorder (that would change the result); kLanes independent
// partial sums, added in a fixed order at the end, run in vector registers and give the
// same result on every build. Used where short or long reductions decide an op's speed
// (layer norm rows, bias gradients).
//
//   const double s = nn::lane_sum<double>(n, [x](Index i) { return double(x[i]); });
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

inline constexpr Index kLanes = 8;

// Sum over i in [0, n) of term(i), accumulated in Acc.
template <typename Acc, typename Term>
Acc lane_sum(Index n, Term term) {
  Acc acc[kLanes] = {};
  Index i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    for (Index k = 0; k < kLanes; ++k) acc[k] += term(i + k);
  }
  for (; i < n; ++i) acc[i % kLanes] += term(i);
  Acc s = 0;
  for (Index k = 0; k < kLanes; ++k) s += acc[k];
  return s;
}

}  // namespace erd::nn
