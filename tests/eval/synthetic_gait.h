// A smooth periodic exp-map "gait" for the long-synthesis tests (eval/long_term.h,
// eval/synthesis.h): hips, a knee and a shoulder swing at `hz` with their own phases.
#pragma once

#include <cmath>
#include <numbers>

#include "erd/core/frames.h"

namespace erd::testing {

inline constexpr double kGaitFps = 25.0;

// Frame t is at time (t + shift) / 25 s. Joints 1 and 6 (dims 6-8, 21-23) move in all three
// dims, as pskl_expmap requires.
inline Frames gait(Index T, double hz, double shift = 0.0) {
  Frames m(T, 99, 0.0f);
  const int dims[] = {6, 7, 8, 18, 21, 22, 23, 51};
  for (Index t = 0; t < T; ++t) {
    const double time = (static_cast<double>(t) + shift) / kGaitFps;
    for (int i = 0; i < 8; ++i)
      m(t, dims[i]) =
          static_cast<float>(0.4 * std::sin(2 * std::numbers::pi * hz * time + 0.9 * i));
  }
  return m;
}

}  // namespace erd::testing
