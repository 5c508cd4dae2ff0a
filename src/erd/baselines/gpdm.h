// File: baselines/gpdm.h
//
// The Gaussian Process Dynamical Model of Wang, Fleet and Hertzmann (PAMI 2008), a baseline
// of the ERD paper's Table 1, ported from Jack Wang's MATLAB code (docs/spec/baselines.md 2):
//   - poses Y [N, D] (mean-centred, not rescaled) are the outputs of a GP over latent
//     points X [N, q] (q = 3) with the RBF kernel k_Y = th2 exp(-th1/2 |x - x'|^2) + d/th3
//     and per-dimension scales w_d (closed form, th2 frozen at 1: W carries the scale);
//   - the latent trajectory follows a second GP, the dynamics: input [x_{t-1}, x_{t-2}],
//     output the velocity x_t - x_{t-1} (the reference's model type [0 1 5]), kernel
//     k_X = a1 x.x' + a3 exp(-a2/2 |x - x'|^2) + d/a4;
//   - X and the log-hyperparameters minimise the negative log posterior (2.4) with the
//     priors of the reference (1/theta, 1/alpha, a half-normal on w, unit Gaussians on each
//     sequence's first point and first velocity), by netlab's scaled conjugate gradient in
//     100 outer iterations of 10 cycles, W updated in closed form before each (2.7).
// Prediction (2.9): the mean of the dynamics GP iterated from two latent points, each mapped
// to a pose by the mean of the observation GP. A test prefix is placed in latent space
// either by MAP with the model fixed (mode A, default) or by the nearest training frame
// (mode B) (2.10). Everything GP is in double (2.12).
//
//   baselines::Gpdm gpdm(sequences, baselines::GpdmConfig{});   // D-dim frames per sequence
//   baselines::GpdmFitState state;
//   while (!gpdm.fit_step(state).stop) {}
//   Frames future = gpdm.predict(prefix, 14, baselines::GpdmConditioning::kMap);
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "erd/core/frames.h"
#include "erd/nn/cholesky.h"

namespace erd::baselines {

// The largest training set (plus prefix) the model accepts: its kernel matrices take
// 8 N^2 bytes each (800 MB at this size), and a fit costs O(N^3) per evaluation.
inline constexpr Index kGpdmMaxFrames = 10000;

struct GpdmConfig {
  Index latent_dims = 3;     // q
  bool second_order = true;  // false: input x_{t-1}, output x_t (model type [2 0 5])
  double balance = 1.0;      // lambda_b (the balanced GPDM would use D/q)
  double w_variance = 1e6;   // kappa^2 of the half-normal prior on w
  Index outer_iterations = 100;
  Index cycles = 10;        // SCG cycles per outer iteration (grows by 10 after no progress)
  Index map_restarts = 20;  // mode A: SCG restarts of `cycles` cycles each
};

enum class GpdmConditioning { kMap, kNearest };

// Everything the objective depends on. Rows of Y and X are the frames of all sequences
// stacked; `starts` holds each sequence's first row (ascending, the first is 0).
struct GpdmState {
  Index N = 0, D = 0, q = 3;
  std::vector<double> Y;              // [N, D] mean-centred
  std::vector<double> X;              // [N, q]
  std::vector<Index> starts;          // sequence starts
  std::array<double, 3> log_theta{};  // ln (th1, th2, th3)
  std::array<double, 4> log_alpha{};  // ln (a1, a2, a3, a4), the code's order
  std::vector<double> w;              // [D]
};

struct GpdmGradient {
  std::vector<double> dX;  // [N, q]
  std::array<double, 3> dlog_theta{};
  std::array<double, 4> dlog_alpha{};
};

// The negative log posterior L (docs/spec/baselines.md 2.4); fills `grad` unless it is null. A
// kernel matrix that is not positive definite throws kNumeric (nn::cholesky). The object keeps its
// work buffers between calls (an optimiser evaluates it thousands of times).
class GpdmObjective {
 public:
  explicit GpdmObjective(GpdmConfig config);
  ~GpdmObjective();
  double operator()(const GpdmState& s, GpdmGradient* grad);

 private:
  struct Buffers;
  GpdmConfig config_;
  std::unique_ptr<Buffers> b_;
};

// One evaluation with fresh buffers (tests, single calls).
double gpdm_objective(const GpdmState& s, const GpdmConfig& config, GpdmGradient* grad);

// The per-dimension scales that minimise L for the current X and theta (2.6).
std::vector<double> gpdm_optimal_w(const GpdmState& s, const GpdmConfig& config);

// Where an interrupted fit resumes: the next outer iteration, its cycle budget, and the
// values the stopping rule compares with.
struct GpdmFitState {
  Index outer = 0;  // outer iterations done
  Index cycles = 10;
  double last_value = 0.0;
  bool settled = false;  // the stopping rule held: more iterations would not move the fit
};

struct GpdmStepResult {
  double value = 0.0;  // L after this outer iteration
  Index cycles_run = 0;
  bool stop = false;  // the reference's stopping rule held, or the iterations are used up
};

class Gpdm {
 public:
  // sequences: frames of D dims (the caller drops constant dims); each is one segment and
  // needs at least 3 frames. X starts from the sphered PCA of the centred frames.
  Gpdm(const std::vector<Frames>& sequences, GpdmConfig config);
  // A fitted model (from a file): the centred data, its mean, latents and parameters.
  Gpdm(GpdmState state, std::vector<double> mean, GpdmConfig config);

  // One outer iteration of the reference's fitting loop (2.7).
  GpdmStepResult fit_step(GpdmFitState& fit);
  bool fit_finished(const GpdmFitState& fit) const {
    return fit.settled || fit.outer >= config_.outer_iterations;
  }
  // A resumed fit may be given more (or fewer) outer iterations than it started with.
  void set_outer_iterations(Index n) { config_.outer_iterations = n; }

  // Continues `prefix` (>= 2 frames of D dims, not centred) by n_future frames.
  Frames predict(const Frames& prefix, Index n_future, GpdmConditioning mode) const;
  // The latent points the conditioning gives the prefix frames ([P, q]).
  std::vector<double> condition(const Frames& prefix, GpdmConditioning mode) const;

  const GpdmState& state() const { return s_; }
  bool fitted() const { return !kinv_y_.empty(); }
  const std::vector<double>& mean() const { return mean_; }
  const GpdmConfig& config() const { return config_; }
  double objective() const { return gpdm_objective(s_, config_, nullptr); }

 private:
  friend class GpdmPrefixObjective;
  void prepare_prediction();  // factorises the training K_Y and K_X, caches the solves
  std::vector<double> decode(std::span<const double> x) const;  // latent -> centred pose

  GpdmState s_;
  std::vector<double> mean_;  // [D]
  GpdmConfig config_;
  nn::Cholesky chol_y_, chol_x_;   // of the training K_Y [N, N] and K_X [Np, Np]
  std::vector<double> kinv_y_;     // K_Y^-1 Y [N, D]
  std::vector<double> x_in_;       // dynamics inputs [Np, q or 2q]
  std::vector<double> x_out_;      // dynamics outputs [Np, q]
  std::vector<double> kinv_xout_;  // K_X^-1 X_out [Np, q]
};

// Mode A's objective (docs/spec/baselines.md 2.10) as a function of the prefix latents alone: L of
// the training data plus the prefix as a new sequence, training latents and parameters
// fixed. The training blocks of K_Y and K_X are factorised once (Gpdm keeps them), so an
// evaluation works on Schur complements in O(N^2 M) instead of refactorising the
// (N + M)-square matrices in O((N + M)^3): for K = [A B; B^T C] with A fixed,
//   ln|K| = ln|A| + ln|S|,  S = C - B^T A^-1 B,
//   Z^T K^-1 Z = Z1^T A^-1 Z1 + R^T S^-1 R,  R = Z2 - B^T A^-1 Z1.
// Its value equals gpdm_objective on the joint state, constants included (tested).
class GpdmPrefixObjective {
 public:
  // prefix: M >= 3 frames of D dims, not centred. The model must be fitted.
  GpdmPrefixObjective(const Gpdm& model, const Frames& prefix);
  // x_new: [M, q]; fills grad ([M, q]) unless it is empty.
  double operator()(std::span<const double> x_new, std::span<double> grad);

 private:
  const Gpdm& m_;
  Index M_;
  std::vector<double> y_new_;  // centred prefix times W [M, D]
  double constant_ = 0.0;      // the terms that do not depend on x_new
};

}  // namespace erd::baselines
