// File: baselines/zero_velocity.h
//
// The zero-velocity baseline (Martinez et al. 2017; docs/spec/protocol.md 5): every future frame is
// the last observed frame. The baseline that most learned models of the era did not beat
// at short horizons.
#pragma once

#include "erd/core/frames.h"

namespace erd::baselines {

// observed: [n_observed >= 1, D] -> [n_future, D].
Frames zero_velocity_predict(const Frames& observed, Index n_future);

}  // namespace erd::baselines
