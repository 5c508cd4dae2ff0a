// File: train/data_parallel.h
//
// Data-parallel steps over the ranks of core/dist.h. Every rank builds the same global batch
// order (same seed) and takes a contiguous share of its windows; the losses are means over a
// rank's windows, so each rank's gradient is weighted by its share before one allreduce of
// the flat buffer makes the global-batch mean on every rank. Clipping and the optimiser then
// run identically everywhere. With one rank nothing is scaled or summed, so a plain run is
// bitwise what it was before.
#pragma once

#include <span>

#include "erd/core/types.h"

namespace erd::train {

struct Shard {
  Index begin = 0;  // first window of the global batch this rank takes
  Index count = 0;  // may be 0 when there are more ranks than windows
};
Shard shard_of(Index batch);

// grads: this rank's gradient of its mean loss over `local` windows (zero when local = 0).
// Returns the loss of the global batch of `batch` windows; grads become its gradient.
double reduce_step(std::span<float> grads, double local_loss, Index local, Index batch);

}  // namespace erd::train
