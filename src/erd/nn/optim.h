// File: nn/optim.h
//
// Optimisers and gradient clipping on flat buffers (all parameters at once).
//  - SGD with classical momentum in the reference's form (docs/spec/protocol.md 7.5):
//      v <- mu v - lr g;  theta <- theta + v
//  - Adam (Kingma and Ba 2015) with bias correction.
//  - Global L2-norm clipping: if |g| >= max, g <- g * max / |g| (the reference clips at 25).
// Norms accumulate in double.
#pragma once

#include <span>
#include <vector>

#include "erd/core/frames.h"

namespace erd::nn {

double global_norm(std::span<const float> g);
// Returns the norm before clipping.
double clip_global_norm(std::span<float> g, double max_norm);

struct SgdMomentum {
  double momentum = 0.99;
  FloatBuffer velocity;  // sized on first step
  void step(std::span<float> params, std::span<const float> grads, double lr);
};

struct Adam {
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  long long t = 0;
  FloatBuffer m;
  FloatBuffer v;
  void step(std::span<float> params, std::span<const float> grads, double lr);
};

// Learning rate after `iteration` steps: base * product of the factors of every boundary
// already passed (the reference: x0.1 after 1500 and after 4500 iterations).
struct StepSchedule {
  double base = 1e-3;
  std::vector<std::pair<long long, double>> boundaries;  // (iteration, factor)
  double at(long long iteration) const;
};

}  // namespace erd::nn
