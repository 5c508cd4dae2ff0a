// File: nn/cholesky.h
//
// Symmetric positive-definite matrices in double: the Cholesky factor, its log-determinant,
// solves and the explicit inverse, through LAPACK (OpenBLAS's dpotrf/dpotrs/dpotri, which
// use both cores). Gaussian-process code (the GPDM baseline) needs all four: log|K| and
// K^-1 Y for the likelihood, K^-1 itself for the gradient (docs/spec/baselines.md 2.12).
//
// A matrix that is not numerically positive definite gets diagonal jitter
// 1e-8 * mean(diag K), multiplied by 10 up to five times; the jitter used is returned so
// the caller can report it, and a matrix that still fails throws kNumeric.
//
//   const nn::Cholesky c = nn::cholesky(K, n, "K_Y");   // or c.factor(K, n, "K_Y") to reuse
//   storage double logdet = c.log_det(); c.solve(B, n_rhs);            // B <- K^-1 B, B row-major
//   [n, n_rhs]
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "erd/core/types.h"

namespace erd::nn {

class Cholesky {
 public:
  // K: [n, n] symmetric (only its lower triangle is read). `what` names the matrix in errors.
  // Reuses this object's storage, so a loop that refactors allocates nothing.
  void factor(std::span<const double> K, Index n, std::string_view what);

  Index size() const { return n_; }
  // The diagonal jitter that had to be added (0 for a well-conditioned matrix).
  double jitter() const { return jitter_; }
  double log_det() const;
  // b: [n, n_rhs] row-major, overwritten by K^-1 b.
  void solve(std::span<double> b, Index n_rhs) const;
  // K^-1, full symmetric [n, n], into `out` (resized).
  void inverse(std::vector<double>& out) const;

 private:
  Index n_ = 0;
  double jitter_ = 0.0;
  std::vector<double> factor_;  // the lower factor L (K + jitter I = L L^T), row-major
};

Cholesky cholesky(std::span<const double> K, Index n, std::string_view what);

}  // namespace erd::nn
