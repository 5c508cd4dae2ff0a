// File: train/benchmark.h
//
// The measurement behind `erd bench` and bench/bench_erd: the median time of a full
// training step (forward, loss, backward, global-norm clipping, SGD momentum update) on a
// batch of random normalised frames, and of one generation step at batch 1 (one frame in,
// state carried, one frame out), for a model configuration. Inputs come from a fixed seed.
#pragma once

#include "erd/models/erd.h"

namespace erd::train {

struct BenchResult {
  double train_step_s;  // median over the timed steps
  double gen_step_ms;   // median over 20 steps
  double train_gflop;   // matrix-product FLOPs of one training step, in 1e9
};

BenchResult benchmark_model(const models::ErdConfig& config, Index batch, Index seq, int steps);

// FLOPs of the matrix products of one forward pass over T*B frames (2 per multiply-add);
// backward is twice that.
double forward_flops(const models::ErdConfig& config, Index rows);

}  // namespace erd::train
