// File: baselines/crbm.h
//
// The conditional restricted Boltzmann machine of Taylor, Hinton and Roweis (NIPS 2006), a
// baseline of the ERD paper's Table 1, ported from the authors' MATLAB demo (docs/spec/baselines.md
// 1): Gaussian visibles (z-scored frames, sigma 1), binary hiddens, autoregressive (A) and
// past-to-hidden (B) connections of order n that act as dynamic biases,
//   b^ = b + sum_k A_k v_{t-k},   c^ = c + sum_k B_k v_{t-k},
//   p(h = 1 | v) = sigmoid(W v + c^),   E[v | h] = b^ + W^T h.
// CD-1 exactly as the reference: sampled binary positive hiddens, mean negative visibles,
// probability negative hiddens; momentum 0 for epochs 1-5 then 0.9; weight decay 2e-4 on
// W, A, B inside the learning-rate product; batches of 100 from one permutation, never
// crossing a sequence boundary. Generation: 30 Gibbs iterations per frame from the previous
// frame plus 0.01 noise, then a mean-field step with the last hidden probabilities.
#pragma once

#include <vector>

#include "erd/core/frames.h"
#include "erd/core/rng.h"

namespace erd::baselines {

struct CrbmConfig {
  Index hidden = 150;
  Index order = 3;
  double learning_rate = 1e-3;
  double weight_decay = 2e-4;
  double momentum = 0.9;
  Index momentum_from_epoch = 6;  // 1-based, as the reference
  Index batch = 100;
  Index gibbs = 30;
};

class Crbm {
 public:
  // Parameters drawn as the reference: W, A, B, b ~ 0.01 N(0, 1); c ~ -1 + 0.01 N(0, 1).
  Crbm(Index dims, CrbmConfig config, Rng& init);

  Index dims() const { return D_; }
  const CrbmConfig& config() const { return config_; }

  // Dynamic biases of one case; history = [v_{t-1}, ..., v_{t-n}] ([n*D]).
  void dynamic_biases(const float* history, float* b_hat, float* c_hat) const;
  // p(h = 1 | v) for one case.
  void hidden_probabilities(const float* v, const float* c_hat, float* p) const;

  // Training data: z-scored sequences. Builds the valid cases (every frame after the first
  // n of each sequence) and their one fixed permutation.
  void set_training_data(const std::vector<Frames>& sequences, Rng& shuffle);
  // One epoch (1-based `epoch` picks the momentum); returns sum over cases of |v - v-|^2.
  double train_epoch(Index epoch, Rng& sample);
  Index cases() const { return static_cast<Index>(cases_.size()); }

  // Continues z-scored frames (at least `order` of them) by n_future frames.
  Frames generate(const Frames& prefix, Index n_future, Rng& rng) const;

  // Flat parameter access for saving: W [H, D], A [D, n D], B [H, n D], b [D], c [H].
  std::vector<float>& W() { return W_; }
  std::vector<float>& A() { return A_; }
  std::vector<float>& B() { return B_; }
  std::vector<float>& b() { return b_; }
  std::vector<float>& c() { return c_; }
  // The momentum increments, so that a resumed training continues exactly.
  std::vector<std::vector<float>*> increments() { return {&dW_, &dA_, &dB_, &db_, &dc_}; }

 private:
  Index D_, H_, n_;
  CrbmConfig config_;
  std::vector<float> W_, A_, B_, b_, c_;
  std::vector<float> dW_, dA_, dB_, db_, dc_;  // momentum increments
  Frames data_;                                // all sequences stacked
  std::vector<Index> cases_;                   // row of frame t in data_, permuted once
};

}  // namespace erd::baselines
