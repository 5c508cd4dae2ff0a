// File: nn/loss.h
//
// Losses over a time-major batch of predictions [T, B, O], summed over time and output
// dims and averaged over the B sequences, as the reference trains (docs/spec/protocol.md 7.5: its
// euclidean_loss is T*D times the mean squared error). Both return the loss and write its
// gradient with respect to the network output (overwriting, not accumulating: a loss is
// the first link of backward).
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

// y, target: [T, B, D] -> dy: [T, B, D]. L = (1/B) sum (y - target)^2.
template <typename T>
double euclidean_loss(const T* y, const T* target, Index steps, Index B, Index D, T* dy);

// The mixture density output of the ERD paper (section 3.1): per frame, K diagonal
// Gaussians over the D target dims. The network output row is laid out as
//   [ logits (K) | means (K*D) | log-variance parameters s (K*D) ]
// with weights softmax(logits) and variances exp(s) + variance_pad (the pad keeps a
// component from collapsing onto a single training frame).
// L = -(1/B) sum_{t,b} log sum_k pi_k N(target | mu_k, diag(var_k)), by log-sum-exp.
struct GmmConfig {
  Index components = 5;
  double variance_pad = 1e-4;
};
constexpr Index gmm_output_size(Index K, Index D) { return K * (1 + 2 * D); }

// y: [T, B, K(1 + 2D)], target: [T, B, D] -> dy like y.
template <typename T>
double gmm_loss(const T* y, const T* target, Index steps, Index B, Index D, const GmmConfig& config,
                T* dy);

// Decoding one output row y [K(1 + 2D)] into a frame [D]: the mean of the most probable
// component (the paper's reported setting), or a sample drawn with the given uniform and
// standard normal variates (u in [0, 1), normals [D]) so the caller owns the randomness.
// The temperature scales the sample as sketch-rnn's does (Ha & Eck 2018, section 4): weights
// softmax(logits / mixture), variances (exp(s) + pad) * variance; 1 and 1 are the model's own
// distribution, towards 0 the most probable mean. The two may differ: a variance temperature
// of 0 draws the component and takes its mean, so that the motion switches between the
// mixture's modes without the frame-to-frame noise that no 25 fps motion has.
struct GmmTemperature {
  double mixture = 1.0;   // > 0
  double variance = 1.0;  // >= 0
  GmmTemperature() = default;
  GmmTemperature(double both) : mixture(both), variance(both) {}  // NOLINT: one number, both
  GmmTemperature(double m, double v) : mixture(m), variance(v) {}
};
template <typename T>
void gmm_most_probable_mean(const T* y, Index D, const GmmConfig& config, T* frame);
template <typename T>
void gmm_sample(const T* y, Index D, const GmmConfig& config, double u, const double* normals,
                T* frame, GmmTemperature temperature = {});

}  // namespace erd::nn
