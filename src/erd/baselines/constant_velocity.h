// File: baselines/constant_velocity.h
//
// The constant-velocity baseline: the last observed per-frame change continues,
// x(n + k) = x(n) + k * (x(n) - x(n - 1)), applied to every dim of the raw exp-map frame
// (a linear extrapolation of the rotation vectors, not a rotation-group one). Dims that are
// constant in the data stay constant. It overshoots quickly, which is the point of
// reporting it: velocity alone is a poor model of human motion beyond ~100 ms.
#pragma once

#include "erd/core/frames.h"

namespace erd::baselines {

// observed: [n_observed >= 2, D] -> [n_future, D].
Frames constant_velocity_predict(const Frames& observed, Index n_future);

}  // namespace erd::baselines
