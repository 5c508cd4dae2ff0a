// File: nn/scg.h
//
// Scaled conjugate gradient (Moller 1993) as netlab's scg.m implements it, the optimiser
// of the GPDM reference code (docs/spec/baselines.md 2.7): conjugate directions with a
// Levenberg-Marquardt-style scale beta instead of a line search, the curvature along the
// direction probed by a finite difference of gradients. One cycle costs two gradients
// (the probe and the new point) and one value; a rejected step costs one value.
//
//   nn::ScgObjective f = [&](std::span<const double> x, std::span<double> grad) {
//     ... return value; fill grad when it is not empty ...
//   };
//   nn::ScgResult r = nn::scg_minimize(f, x, {.cycles = 10});
#pragma once

#include <functional>
#include <span>
#include <vector>

#include "erd/core/types.h"

namespace erd::nn {

// Returns f(x); writes the gradient into `grad` unless it is empty (value-only calls are
// cheaper for objectives that need a matrix inverse only for the gradient).
using ScgObjective = std::function<double(std::span<const double> x, std::span<double> grad)>;

struct ScgOptions {
  Index cycles = 100;   // netlab options(14)
  double tol_x = 1e-4;  // options(2): largest step component
  double tol_f = 1e-4;  // options(3): change of the value
};

struct ScgResult {
  double first_value = 0.0;
  double value = 0.0;      // the last accepted value
  Index cycles = 0;        // cycles run, accepted or not
  bool converged = false;  // stopped on the tolerances (or a zero gradient) before the limit
};

// Minimises f from x (updated in place).
ScgResult scg_minimize(const ScgObjective& f, std::vector<double>& x, const ScgOptions& options);

}  // namespace erd::nn
