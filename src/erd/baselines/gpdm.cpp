#include "erd/baselines/gpdm.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include <Eigen/Dense>

#include "erd/core/error.h"
#include "erd/nn/cholesky.h"
#include "erd/nn/gemm.h"
#include "erd/nn/scg.h"

namespace erd::baselines {
namespace {

const double kLog2Pi = std::log(2.0 * std::numbers::pi);

std::size_t at(Index r, Index c, Index cols) { return static_cast<std::size_t>(r * cols + c); }

// Every kernel evaluation clamps its hyperparameters to [1e-6, 1e6]; the optimised
// log-parameters themselves are not clamped (thetaConstrain.m).
double constrained(double log_value) { return std::clamp(std::exp(log_value), 1e-6, 1e6); }

// Pairwise squared distances of the rows of A [n, k] and B [m, k], negatives clipped to 0.
void squared_distances(const double* A, Index n, const double* B, Index m, Index k,
                       std::vector<double>& d2) {
  d2.resize(static_cast<std::size_t>(n * m));
  for (Index i = 0; i < n; ++i) {
    for (Index j = 0; j < m; ++j) {
      double s = 0.0;
      for (Index c = 0; c < k; ++c) {
        const double diff = A[at(i, c, k)] - B[at(j, c, k)];
        s += diff * diff;
      }
      d2[at(i, j, m)] = std::max(s, 0.0);
    }
  }
}

void rbf(const std::vector<double>& d2, double inv_width, double amplitude,
         std::vector<double>& k) {
  k.resize(d2.size());
  for (std::size_t i = 0; i < d2.size(); ++i) k[i] = amplitude * std::exp(-0.5 * inv_width * d2[i]);
}

// The rows of the dynamics GP (docs/spec/baselines.md 2.3): for each frame t with enough
// predecessors in its own sequence, input [x_{t-1}, x_{t-2}] (second order) or x_{t-1}, and output
// x_t - x_{t-1} or x_t. `frame[r]` is the t of row r.
struct DynamicsRows {
  Index rows = 0, in_dims = 0;
  std::vector<double> in, out;
  std::vector<Index> frame;
};

void dynamics_rows(const GpdmState& s, bool second_order, DynamicsRows& d) {
  const Index q = s.q, lag = second_order ? 2 : 1;
  d.in_dims = lag * q;
  d.in.clear();
  d.out.clear();
  d.frame.clear();
  for (std::size_t k = 0; k < s.starts.size(); ++k) {
    const Index begin = s.starts[k];
    const Index end = k + 1 < s.starts.size() ? s.starts[k + 1] : s.N;
    for (Index t = begin + lag; t < end; ++t) {
      d.frame.push_back(t);
      for (Index l = 1; l <= lag; ++l)
        for (Index c = 0; c < q; ++c) d.in.push_back(s.X[at(t - l, c, q)]);
      for (Index c = 0; c < q; ++c)
        d.out.push_back(s.X[at(t, c, q)] - (second_order ? s.X[at(t - 1, c, q)] : 0.0));
    }
  }
  d.rows = static_cast<Index>(d.frame.size());
}

void check_state(const GpdmState& s) {
  ERD_CHECK(s.N >= 3 && s.D >= 1 && s.q >= 1, ErrorKind::kShape, "GPDM: N = ", s.N, ", D = ", s.D,
            ", q = ", s.q, "; expected N >= 3, D >= 1, q >= 1");
  // Every evaluation holds several N x N matrices in double: checked before any is sized.
  ERD_CHECK(s.N <= kGpdmMaxFrames, ErrorKind::kInvalidArgument, "GPDM: ", s.N, " frames; at most ",
            kGpdmMaxFrames, " fit (each N x N kernel matrix takes 8 N^2 bytes)");
  ERD_CHECK(static_cast<Index>(s.Y.size()) == s.N * s.D, ErrorKind::kShape, "GPDM: Y has ",
            s.Y.size(), " values, expected N*D = ", s.N * s.D);
  ERD_CHECK(static_cast<Index>(s.X.size()) == s.N * s.q, ErrorKind::kShape, "GPDM: X has ",
            s.X.size(), " values, expected N*q = ", s.N * s.q);
  ERD_CHECK(static_cast<Index>(s.w.size()) == s.D, ErrorKind::kShape, "GPDM: w has ", s.w.size(),
            " values, expected D = ", s.D);
  ERD_CHECK(!s.starts.empty() && s.starts[0] == 0, ErrorKind::kInvalidArgument,
            "GPDM: the first sequence must start at row 0");
  for (std::size_t k = 0; k < s.starts.size(); ++k) {
    const Index end = k + 1 < s.starts.size() ? s.starts[k + 1] : s.N;
    ERD_CHECK(end - s.starts[k] >= 3, ErrorKind::kInvalidArgument, "GPDM: sequence ", k, " has ",
              end - s.starts[k], " frames, expected at least 3");
  }
}

// K_Y = th2 exp(-th1/2 d2) + I/th3 from the latents, with its RBF part and distances.
void observation_kernel(const GpdmState& s, std::vector<double>& d2, std::vector<double>& k_rbf,
                        std::vector<double>& K) {
  squared_distances(s.X.data(), s.N, s.X.data(), s.N, s.q, d2);
  rbf(d2, constrained(s.log_theta[0]), constrained(s.log_theta[1]), k_rbf);
  K = k_rbf;
  for (Index i = 0; i < s.N; ++i) K[at(i, i, s.N)] += 1.0 / constrained(s.log_theta[2]);
}

// dX += -2 c (diag(G 1) X - G X) for G [n, n] = Gamma o K_rbf: the gradient of
// tr(Gamma K_rbf) through the RBF distances, c being its inverse squared width.
void add_rbf_input_gradient(const std::vector<double>& G, const double* X, Index n, Index k,
                            double inv_width, std::vector<double>& GX, double* dX) {
  GX.resize(static_cast<std::size_t>(n * k));
  nn::gemm<double>(false, false, n, k, n, 1.0, G.data(), n, X, k, 0.0, GX.data(), k);
  for (Index i = 0; i < n; ++i) {
    double row = 0.0;
    for (Index j = 0; j < n; ++j) row += G[at(i, j, n)];
    for (Index c = 0; c < k; ++c)
      dX[at(i, c, k)] += -2.0 * inv_width * (row * X[at(i, c, k)] - GX[at(i, c, k)]);
  }
}

double sum_product(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

double trace(const std::vector<double>& m, Index n) {
  double s = 0.0;
  for (Index i = 0; i < n; ++i) s += m[at(i, i, n)];
  return s;
}

// Gamma = scale/2 (k K^-1 - B B^T) for B = K^-1 Z [n, k]: dL/dK of k/2 ln|K| + 1/2 tr(Z^T K^-1 Z).
void kernel_gradient(const nn::Cholesky& chol, const std::vector<double>& B, Index n, Index k,
                     double scale, std::vector<double>& gamma) {
  chol.inverse(gamma);
  nn::gemm<double>(false, true, n, n, k, -0.5 * scale, B.data(), k, B.data(), k,
                   0.5 * scale * static_cast<double>(k), gamma.data(), n);
}

// The unit Gaussians on a sequence's first latent point and, second order, its first
// velocity (docs/spec/baselines.md 2.4), without their normaliser:
// 1/2 |x_s|^2 + 1/2 |x_{s+1} - x_s|^2 for the sequence starting at row `start` of X [., q].
double start_prior(const double* X, Index start, Index q, bool second_order) {
  double v = 0.0;
  for (Index c = 0; c < q; ++c) {
    const double x0 = X[at(start, c, q)];
    v += 0.5 * x0 * x0;
    if (second_order) {
      const double v0 = X[at(start + 1, c, q)] - x0;
      v += 0.5 * v0 * v0;
    }
  }
  return v;
}

// dX += scale * d start_prior / dX.
void add_start_prior_gradient(const double* X, Index start, Index q, bool second_order,
                              double scale, double* dX) {
  for (Index c = 0; c < q; ++c) {
    const double x0 = X[at(start, c, q)];
    if (second_order) {
      const double v0 = X[at(start + 1, c, q)] - x0;
      dX[at(start, c, q)] += scale * (x0 - v0);
      dX[at(start + 1, c, q)] += scale * v0;
    } else {
      dX[at(start, c, q)] += scale * x0;
    }
  }
}

// The terms of L in w and the hyperparameter priors alone, for N observed frames:
// -N sum ln w_d, the half-normal prior on w, and the 1/theta and 1/alpha priors.
double scale_and_prior_terms(const GpdmState& s, double N, double kappa2) {
  const double Dd = static_cast<double>(s.D);
  double sum_log_w = 0.0, sum_w2 = 0.0;
  for (double wd : s.w) {
    sum_log_w += std::log(wd);
    sum_w2 += wd * wd;
  }
  double L = -N * sum_log_w;
  L += s.log_theta[0] + s.log_theta[1] + s.log_theta[2];  // p(theta) ~ prod 1/theta_i
  L += -Dd * std::log(2.0) + 0.5 * Dd * std::log(2.0 * std::numbers::pi * kappa2) +
       sum_w2 / (2.0 * kappa2);
  L += s.log_alpha[0] + s.log_alpha[1] + s.log_alpha[2] + s.log_alpha[3];  // prod 1/alpha_j
  return L;
}

}  // namespace

// The work buffers of one evaluation; kept between evaluations so that a fit of thousands
// of them allocates nothing (freeing megabyte matrices each time costs more than the
// arithmetic on a virtual machine: every munmap flushes the TLB).
struct GpdmObjective::Buffers {
  std::vector<double> d2, k_rbf, K, A, G, GX, gamma;
  std::vector<double> d2x, kx_rbf, lin, KX, B, d_in;
  DynamicsRows dyn;
  nn::Cholesky chol_y, chol_x;
};

GpdmObjective::GpdmObjective(GpdmConfig config)
    : config_(config), b_(std::make_unique<Buffers>()) {}
GpdmObjective::~GpdmObjective() = default;

double GpdmObjective::operator()(const GpdmState& s, GpdmGradient* grad) {
  check_state(s);
  Buffers& b = *b_;
  const Index N = s.N, D = s.D, q = s.q;
  const double lambda = config_.balance, kappa2 = config_.w_variance;

  // Observations: (DN/2) ln 2pi + (D/2) ln|K_Y| + 1/2 tr(Yw^T K_Y^-1 Yw) - N sum ln w.
  const double th1 = constrained(s.log_theta[0]), th3 = constrained(s.log_theta[2]);
  observation_kernel(s, b.d2, b.k_rbf, b.K);
  b.chol_y.factor(b.K, N, "GPDM K_Y");
  b.A.resize(static_cast<std::size_t>(N * D));  // K_Y^-1 Y W
  for (Index i = 0; i < N; ++i)
    for (Index d = 0; d < D; ++d)
      b.A[at(i, d, D)] = s.Y[at(i, d, D)] * s.w[static_cast<std::size_t>(d)];
  b.chol_y.solve(b.A, D);
  double fit_y = 0.0;
  for (Index i = 0; i < N; ++i)
    for (Index d = 0; d < D; ++d)
      fit_y += s.Y[at(i, d, D)] * s.w[static_cast<std::size_t>(d)] * b.A[at(i, d, D)];
  const double Nd = static_cast<double>(N), Dd = static_cast<double>(D),
               qd = static_cast<double>(q);
  double L = 0.5 * Dd * Nd * kLog2Pi + 0.5 * Dd * b.chol_y.log_det() + 0.5 * fit_y +
             scale_and_prior_terms(s, Nd, kappa2);

  // Dynamics: lambda [ (q Np/2) ln 2pi + (q/2) ln|K_X| + 1/2 tr(Xout^T K_X^-1 Xout) + starts ].
  DynamicsRows& dyn = b.dyn;
  dynamics_rows(s, config_.second_order, dyn);
  const Index Np = dyn.rows, Qi = dyn.in_dims;
  const double a1 = constrained(s.log_alpha[0]), a2 = constrained(s.log_alpha[1]),
               a3 = constrained(s.log_alpha[2]), a4 = constrained(s.log_alpha[3]);
  squared_distances(dyn.in.data(), Np, dyn.in.data(), Np, Qi, b.d2x);
  rbf(b.d2x, a2, a3, b.kx_rbf);
  b.lin.resize(static_cast<std::size_t>(Np * Np));
  nn::gemm<double>(false, true, Np, Np, Qi, 1.0, dyn.in.data(), Qi, dyn.in.data(), Qi, 0.0,
                   b.lin.data(), Np);
  b.KX.resize(b.lin.size());
  for (std::size_t i = 0; i < b.KX.size(); ++i) b.KX[i] = a1 * b.lin[i] + b.kx_rbf[i];
  for (Index i = 0; i < Np; ++i) b.KX[at(i, i, Np)] += 1.0 / a4;
  b.chol_x.factor(b.KX, Np, "GPDM K_X");
  b.B = dyn.out;  // K_X^-1 Xout
  b.chol_x.solve(b.B, q);
  double starts = 0.0;
  for (Index st : s.starts)
    starts += start_prior(s.X.data(), st, q, config_.second_order) +
              (config_.second_order ? qd : 0.5 * qd) * kLog2Pi;
  L += lambda * (0.5 * qd * static_cast<double>(Np) * kLog2Pi + 0.5 * qd * b.chol_x.log_det() +
                 0.5 * sum_product(dyn.out, b.B) + starts);
  if (grad == nullptr) return L;

  // Gradients (docs/spec/baselines.md 2.5). Observation part, Gamma_Y = dL/dK_Y.
  grad->dX.assign(static_cast<std::size_t>(N * q), 0.0);
  kernel_gradient(b.chol_y, b.A, N, D, 1.0, b.gamma);
  b.G.resize(b.gamma.size());
  double sum_dist = 0.0;
  for (std::size_t i = 0; i < b.G.size(); ++i) {
    b.G[i] = b.gamma[i] * b.k_rbf[i];
    sum_dist += -0.5 * b.d2[i] * b.G[i];
  }
  grad->dlog_theta[0] = th1 * sum_dist + 1.0;
  grad->dlog_theta[1] = 0.0;  // REMOVE_REDUNDANT_SCALE: W carries the scale
  grad->dlog_theta[2] = -trace(b.gamma, N) / th3 + 1.0;
  add_rbf_input_gradient(b.G, s.X.data(), N, q, th1, b.GX, grad->dX.data());

  // Dynamics part, Gamma_X = dL/dK_X.
  kernel_gradient(b.chol_x, b.B, Np, q, lambda, b.gamma);
  b.G.resize(b.gamma.size());
  double sum_lin = 0.0, sum_rbf = 0.0;
  sum_dist = 0.0;
  for (std::size_t i = 0; i < b.G.size(); ++i) {
    b.G[i] = b.gamma[i] * b.kx_rbf[i];
    sum_lin += b.gamma[i] * b.lin[i];
    sum_dist += -0.5 * b.d2x[i] * b.G[i];
    sum_rbf += b.G[i];
  }
  grad->dlog_alpha[0] = a1 * sum_lin + 1.0;
  grad->dlog_alpha[1] = a2 * sum_dist + 1.0;
  grad->dlog_alpha[2] = sum_rbf + 1.0;
  grad->dlog_alpha[3] = -trace(b.gamma, Np) / a4 + 1.0;
  b.d_in.resize(static_cast<std::size_t>(Np * Qi));
  nn::gemm<double>(false, false, Np, Qi, Np, 2.0 * a1, b.gamma.data(), Np, dyn.in.data(), Qi, 0.0,
                   b.d_in.data(), Qi);
  add_rbf_input_gradient(b.G, dyn.in.data(), Np, Qi, a2, b.GX, b.d_in.data());
  const Index lag = config_.second_order ? 2 : 1;
  for (Index r = 0; r < Np; ++r) {
    const Index t = dyn.frame[static_cast<std::size_t>(r)];
    for (Index c = 0; c < q; ++c) {
      for (Index l = 1; l <= lag; ++l)
        grad->dX[at(t - l, c, q)] += b.d_in[at(r, (l - 1) * q + c, Qi)];
      const double d_out = lambda * b.B[at(r, c, q)];
      grad->dX[at(t, c, q)] += d_out;
      if (config_.second_order) grad->dX[at(t - 1, c, q)] -= d_out;
    }
  }
  for (Index st : s.starts)
    add_start_prior_gradient(s.X.data(), st, q, config_.second_order, lambda, grad->dX.data());
  return L;
}

double gpdm_objective(const GpdmState& s, const GpdmConfig& config, GpdmGradient* grad) {
  GpdmObjective objective(config);
  return objective(s, grad);
}

std::vector<double> gpdm_optimal_w(const GpdmState& s, const GpdmConfig& config) {
  check_state(s);
  const Index N = s.N, D = s.D;
  std::vector<double> d2, k_rbf, K;
  observation_kernel(s, d2, k_rbf, K);
  std::vector<double> A = s.Y;
  nn::cholesky(K, N, "GPDM K_Y").solve(A, D);
  std::vector<double> w(static_cast<std::size_t>(D));
  for (Index d = 0; d < D; ++d) {
    double quad = 0.0;
    for (Index i = 0; i < N; ++i) quad += s.Y[at(i, d, D)] * A[at(i, d, D)];
    w[static_cast<std::size_t>(d)] =
        std::sqrt(static_cast<double>(N) / (quad + 1.0 / config.w_variance));
  }
  return w;
}

Gpdm::Gpdm(const std::vector<Frames>& sequences, GpdmConfig config) : config_(config) {
  ERD_CHECK(!sequences.empty(), ErrorKind::kInvalidArgument, "GPDM: no training sequences");
  const Index D = sequences[0].cols();
  s_.D = D;
  s_.q = config.latent_dims;
  for (const Frames& seq : sequences) {
    ERD_CHECK(seq.cols() == D, ErrorKind::kShape, "GPDM: a sequence has ", seq.cols(),
              " dims, expected ", D);
    ERD_CHECK(seq.rows() >= 3, ErrorKind::kInvalidArgument, "GPDM: training sequence ",
              s_.starts.size(), " has ", seq.rows(), " frames, expected at least 3");
    s_.starts.push_back(s_.N);
    s_.N += seq.rows();
    for (float v : seq.values()) s_.Y.push_back(v);
  }
  mean_.assign(static_cast<std::size_t>(D), 0.0);
  for (Index i = 0; i < s_.N; ++i)
    for (Index d = 0; d < D; ++d) mean_[static_cast<std::size_t>(d)] += s_.Y[at(i, d, D)];
  for (double& m : mean_) m /= static_cast<double>(s_.N);
  for (Index i = 0; i < s_.N; ++i)
    for (Index d = 0; d < D; ++d) s_.Y[at(i, d, D)] -= mean_[static_cast<std::size_t>(d)];
  ERD_CHECK(s_.q <= D, ErrorKind::kInvalidArgument, "GPDM: latent dims ", s_.q,
            " exceed the data dims ", D);

  // Sphered PCA (netlab pca.m, covariance over N - 1): every latent coordinate starts with
  // unit variance.
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMat> Y(s_.Y.data(), s_.N, D);
  const Eigen::MatrixXd cov = (Y.transpose() * Y) / static_cast<double>(s_.N - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  s_.X.assign(static_cast<std::size_t>(s_.N * s_.q), 0.0);
  Eigen::Map<RowMat> X(s_.X.data(), s_.N, s_.q);
  for (Index k = 0; k < s_.q; ++k) {
    const Index col = D - 1 - k;  // eigenvalues come in ascending order
    const double lambda = std::max(eig.eigenvalues()(col), 0.0);
    ERD_CHECK(lambda > 0.0, ErrorKind::kNumeric, "GPDM: principal component ", k + 1,
              " has zero variance; the data has fewer than ", s_.q, " varying directions");
    X.col(k) = Y * eig.eigenvectors().col(col) / std::sqrt(lambda);
  }
  s_.log_theta = {0.0, 0.0, 1.0};                           // (1, 1, e)
  s_.log_alpha = {std::log(0.9), 0.0, std::log(0.1), 1.0};  // (0.9, 1, 0.1, e)
  s_.w.assign(static_cast<std::size_t>(D), 1.0);
  check_state(s_);
}

Gpdm::Gpdm(GpdmState state, std::vector<double> mean, GpdmConfig config)
    : s_(std::move(state)), mean_(std::move(mean)), config_(config) {
  check_state(s_);
  ERD_CHECK(static_cast<Index>(mean_.size()) == s_.D, ErrorKind::kShape, "GPDM: mean has ",
            mean_.size(), " values, expected D = ", s_.D);
  prepare_prediction();
}

GpdmStepResult Gpdm::fit_step(GpdmFitState& fit) {
  GpdmStepResult result;
  if (fit_finished(fit)) {
    result.stop = true;
    if (!fitted()) prepare_prediction();
    return result;
  }
  const GpdmState before = s_;
  s_.w = gpdm_optimal_w(s_, config_);

  // The optimised vector: [vec(X), ln theta, ln alpha]; W stays fixed inside SCG.
  const std::size_t nx = s_.X.size();
  std::vector<double> params(nx + 7);
  std::copy(s_.X.begin(), s_.X.end(), params.begin());
  std::copy(s_.log_theta.begin(), s_.log_theta.end(), params.begin() + static_cast<long>(nx));
  std::copy(s_.log_alpha.begin(), s_.log_alpha.end(), params.begin() + static_cast<long>(nx) + 3);
  GpdmState work = s_;
  auto unpack = [&](std::span<const double> p) {
    std::copy(p.begin(), p.begin() + static_cast<long>(nx), work.X.begin());
    for (int k = 0; k < 3; ++k)
      work.log_theta[static_cast<std::size_t>(k)] = p[nx + static_cast<std::size_t>(k)];
    for (int k = 0; k < 4; ++k)
      work.log_alpha[static_cast<std::size_t>(k)] = p[nx + 3 + static_cast<std::size_t>(k)];
  };
  GpdmGradient g;
  GpdmObjective L(config_);
  const nn::ScgObjective objective = [&](std::span<const double> p, std::span<double> dp) {
    unpack(p);
    if (dp.empty()) return L(work, nullptr);
    const double value = L(work, &g);
    std::copy(g.dX.begin(), g.dX.end(), dp.begin());
    std::copy(g.dlog_theta.begin(), g.dlog_theta.end(), dp.begin() + static_cast<long>(nx));
    std::copy(g.dlog_alpha.begin(), g.dlog_alpha.end(), dp.begin() + static_cast<long>(nx) + 3);
    return value;
  };
  const nn::ScgResult r = nn::scg_minimize(objective, params, {fit.cycles, 1e-4, 1e-4});
  unpack(params);
  s_.X = work.X;
  s_.log_theta = work.log_theta;
  s_.log_alpha = work.log_alpha;
  result.value = r.value;
  result.cycles_run = r.cycles;

  auto max_change = [](const auto& a, const auto& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
  };
  const double hyper_change = std::max(max_change(s_.log_theta, before.log_theta),
                                       max_change(s_.log_alpha, before.log_alpha));
  ++fit.outer;
  const bool settled = fit.outer >= 2 && std::abs(fit.last_value - r.value) < 1e-4 &&
                       max_change(s_.X, before.X) < 1e-4 && max_change(s_.w, before.w) < 1e-4 &&
                       hyper_change < 1e-4 && r.converged;
  // No progress in a whole budget: the next outer iteration gets 10 more cycles.
  fit.cycles = !r.converged && r.value == r.first_value ? fit.cycles + 10 : config_.cycles;
  fit.last_value = r.value;
  fit.settled = settled;
  result.stop = fit_finished(fit);
  if (result.stop) prepare_prediction();
  return result;
}

void Gpdm::prepare_prediction() {
  const Index N = s_.N, D = s_.D;
  std::vector<double> d2, k_rbf, K;
  observation_kernel(s_, d2, k_rbf, K);
  chol_y_.factor(K, N, "GPDM K_Y");
  kinv_y_ = s_.Y;
  chol_y_.solve(kinv_y_, D);

  DynamicsRows dyn;
  dynamics_rows(s_, config_.second_order, dyn);
  const Index Np = dyn.rows, Qi = dyn.in_dims;
  const double a1 = constrained(s_.log_alpha[0]), a2 = constrained(s_.log_alpha[1]),
               a3 = constrained(s_.log_alpha[2]), a4 = constrained(s_.log_alpha[3]);
  std::vector<double> d2x, KX;
  squared_distances(dyn.in.data(), Np, dyn.in.data(), Np, Qi, d2x);
  rbf(d2x, a2, a3, KX);
  nn::gemm<double>(false, true, Np, Np, Qi, a1, dyn.in.data(), Qi, dyn.in.data(), Qi, 1.0,
                   KX.data(), Np);
  for (Index i = 0; i < Np; ++i) KX[at(i, i, Np)] += 1.0 / a4;
  chol_x_.factor(KX, Np, "GPDM K_X");
  kinv_xout_ = dyn.out;
  chol_x_.solve(kinv_xout_, s_.q);
  x_in_ = std::move(dyn.in);
  x_out_ = std::move(dyn.out);
}

std::vector<double> Gpdm::decode(std::span<const double> x) const {
  const Index N = s_.N, D = s_.D, q = s_.q;
  const double th1 = constrained(s_.log_theta[0]), th2 = constrained(s_.log_theta[1]);
  std::vector<double> k(static_cast<std::size_t>(N));
  for (Index i = 0; i < N; ++i) {
    double d2 = 0.0;
    for (Index c = 0; c < q; ++c) {
      const double diff = x[static_cast<std::size_t>(c)] - s_.X[at(i, c, q)];
      d2 += diff * diff;
    }
    k[static_cast<std::size_t>(i)] = th2 * std::exp(-0.5 * th1 * d2);
  }
  std::vector<double> y(static_cast<std::size_t>(D), 0.0);
  nn::gemm<double>(false, false, 1, D, N, 1.0, k.data(), N, kinv_y_.data(), D, 0.0, y.data(), D);
  return y;
}

std::vector<double> Gpdm::condition(const Frames& prefix, GpdmConditioning mode) const {
  const Index N = s_.N, D = s_.D, q = s_.q, P = prefix.rows();
  ERD_CHECK(prefix.cols() == D, ErrorKind::kShape, "GPDM: the prefix has ", prefix.cols(),
            " dims, expected ", D);
  ERD_CHECK(P >= 3, ErrorKind::kInvalidArgument, "GPDM: the prefix has ", P,
            " frames, expected at least 3");
  std::vector<double> Yp(static_cast<std::size_t>(P * D));
  for (Index t = 0; t < P; ++t)
    for (Index d = 0; d < D; ++d)
      Yp[at(t, d, D)] = prefix(t, d) - mean_[static_cast<std::size_t>(d)];
  // Mode B, and mode A's start: the latent of the training frame nearest in the W-weighted
  // distance sum_d w_d^2 (y_d - y'_d)^2.
  std::vector<double> X(static_cast<std::size_t>(P * q));
  for (Index t = 0; t < P; ++t) {
    double best = std::numeric_limits<double>::infinity();
    Index best_i = 0;
    for (Index i = 0; i < N; ++i) {
      double dist = 0.0;
      for (Index d = 0; d < D; ++d) {
        const double diff =
            (Yp[at(t, d, D)] - s_.Y[at(i, d, D)]) * s_.w[static_cast<std::size_t>(d)];
        dist += diff * diff;
      }
      if (dist < best) {
        best = dist;
        best_i = i;
      }
    }
    for (Index c = 0; c < q; ++c) X[at(t, c, q)] = s_.X[at(best_i, c, q)];
  }
  if (mode == GpdmConditioning::kNearest) return X;

  // Mode A: MAP latents for the prefix with the model fixed.
  GpdmPrefixObjective objective(*this, prefix);
  for (Index restart = 0; restart < config_.map_restarts; ++restart) {
    if (nn::scg_minimize(std::ref(objective), X, {config_.cycles, 1e-4, 1e-4}).converged) break;
  }
  return X;
}

namespace {

// The block terms of one GP: for K = [A B; B^T C] (A the fixed training block, factorised)
// and targets Z = [Z1; Z2] (A^-1 Z1 given), the value k/2 ln|K| + 1/2 tr(Z^T K^-1 Z) less
// its A-only part k/2 ln|A| + 1/2 tr(Z1^T A^-1 Z1), and the gradient blocks
// Gamma12 = dL/dK12 [n, m], Gamma22 = dL/dK22 [m, m], dZ2 = (K^-1 Z)_2 [m, k], all times
// `scale`.
struct BlockTerms {
  double value = 0.0;
  std::vector<double> gamma12, gamma22, dZ2;
};

BlockTerms block_terms(const nn::Cholesky& chol_a, const std::vector<double>& ainv_z1,
                       const std::vector<double>& Bk, const std::vector<double>& Ck,
                       const std::vector<double>& Z2, Index n, Index m, Index k, double scale,
                       bool gradient) {
  BlockTerms out;
  std::vector<double> U = Bk;  // A^-1 B [n, m]
  chol_a.solve(U, m);
  std::vector<double> S = Ck;  // C - B^T A^-1 B
  nn::gemm<double>(true, false, m, m, n, -1.0, Bk.data(), m, U.data(), m, 1.0, S.data(), m);
  const nn::Cholesky chol_s = nn::cholesky(S, m, "GPDM Schur complement");
  std::vector<double> R = Z2;  // Z2 - B^T A^-1 Z1
  nn::gemm<double>(true, false, m, k, n, -1.0, Bk.data(), m, ainv_z1.data(), k, 1.0, R.data(), k);
  std::vector<double> alpha2 = R;  // (K^-1 Z)_2 = S^-1 R
  chol_s.solve(alpha2, k);
  out.value =
      scale * (0.5 * static_cast<double>(k) * chol_s.log_det() + 0.5 * sum_product(R, alpha2));
  if (!gradient) return out;
  std::vector<double> alpha1 = ainv_z1;  // (K^-1 Z)_1 = A^-1 Z1 - U alpha2
  nn::gemm<double>(false, false, n, k, m, -1.0, U.data(), m, alpha2.data(), k, 1.0, alpha1.data(),
                   k);
  std::vector<double> s_inv;
  chol_s.inverse(s_inv);
  const double kd = static_cast<double>(k);
  // (K^-1)_12 = -U S^-1, (K^-1)_22 = S^-1.
  out.gamma12.assign(static_cast<std::size_t>(n * m), 0.0);
  nn::gemm<double>(false, false, n, m, m, -0.5 * scale * kd, U.data(), m, s_inv.data(), m, 0.0,
                   out.gamma12.data(), m);
  nn::gemm<double>(false, true, n, m, k, -0.5 * scale, alpha1.data(), k, alpha2.data(), k, 1.0,
                   out.gamma12.data(), m);
  out.gamma22 = s_inv;
  nn::gemm<double>(false, true, m, m, k, -0.5 * scale, alpha2.data(), k, alpha2.data(), k,
                   0.5 * scale * kd, out.gamma22.data(), m);
  out.dZ2 = std::move(alpha2);
  for (double& v : out.dZ2) v *= scale;
  return out;
}

// Kernel blocks between fixed rows F [n, c] and new rows V [m, c] for
// k(x, x') = lin x.x' + amp exp(-iw/2 |x - x'|^2) (+ noise on the new diagonal), and the
// gradient they send to V: dV_j += 2 sum_i g12_ij dk(F_i, V_j)/dV_j + 2 sum_l g22_jl dk(V_j,
// V_l)/dV_j.
struct KernelParts {
  double lin = 0.0, amp = 1.0, inv_width = 1.0, noise = 0.0;
};

void kernel_blocks(const KernelParts& p, const double* F, Index n, const double* V, Index m,
                   Index c, std::vector<double>& B_rbf, std::vector<double>& C_rbf,
                   std::vector<double>& Bk, std::vector<double>& Ck) {
  squared_distances(F, n, V, m, c, B_rbf);
  rbf(B_rbf, p.inv_width, p.amp, B_rbf);
  squared_distances(V, m, V, m, c, C_rbf);
  rbf(C_rbf, p.inv_width, p.amp, C_rbf);
  Bk = B_rbf;
  Ck = C_rbf;
  if (p.lin != 0.0) {
    nn::gemm<double>(false, true, n, m, c, p.lin, F, c, V, c, 1.0, Bk.data(), m);
    nn::gemm<double>(false, true, m, m, c, p.lin, V, c, V, c, 1.0, Ck.data(), m);
  }
  for (Index j = 0; j < m; ++j) Ck[at(j, j, m)] += p.noise;
}

void add_kernel_input_gradient(const KernelParts& p, const double* F, Index n, const double* V,
                               Index m, Index c, const BlockTerms& t,
                               const std::vector<double>& B_rbf, const std::vector<double>& C_rbf,
                               double* dV) {
  for (Index j = 0; j < m; ++j) {
    for (Index i = 0; i < n; ++i) {
      const double g = 2.0 * t.gamma12[at(i, j, m)];
      if (g == 0.0) continue;
      const double e = B_rbf[at(i, j, m)];
      for (Index d = 0; d < c; ++d)
        dV[at(j, d, c)] +=
            g * (p.lin * F[at(i, d, c)] - p.inv_width * (V[at(j, d, c)] - F[at(i, d, c)]) * e);
    }
    for (Index l = 0; l < m; ++l) {
      const double g = 2.0 * t.gamma22[at(j, l, m)];
      const double e = C_rbf[at(j, l, m)];
      for (Index d = 0; d < c; ++d)
        dV[at(j, d, c)] +=
            g * (p.lin * V[at(l, d, c)] - p.inv_width * (V[at(j, d, c)] - V[at(l, d, c)]) * e);
    }
  }
}

}  // namespace

GpdmPrefixObjective::GpdmPrefixObjective(const Gpdm& model, const Frames& prefix)
    : m_(model), M_(prefix.rows()) {
  const GpdmState& s = model.s_;
  const Index N = s.N, D = s.D, q = s.q;
  ERD_CHECK(model.fitted(), ErrorKind::kInvalidArgument, "GPDM: the model is not fitted");
  ERD_CHECK(prefix.cols() == D && M_ >= 3, ErrorKind::kShape, "GPDM prefix: ", M_, "x",
            prefix.cols(), " frames, expected at least 3 of ", D, " dims");
  y_new_.resize(static_cast<std::size_t>(M_ * D));
  for (Index t = 0; t < M_; ++t)
    for (Index d = 0; d < D; ++d)
      y_new_[at(t, d, D)] = (prefix(t, d) - model.mean_[static_cast<std::size_t>(d)]) *
                            s.w[static_cast<std::size_t>(d)];
  // Everything of L that the prefix latents do not change.
  const GpdmConfig& c = model.config_;
  const double Nt = static_cast<double>(N + M_), Dd = static_cast<double>(D),
               qd = static_cast<double>(q);
  double fit_y = 0.0;
  for (Index i = 0; i < N; ++i)
    for (Index d = 0; d < D; ++d) {
      const double wd = s.w[static_cast<std::size_t>(d)];
      fit_y += s.Y[at(i, d, D)] * wd * wd * model.kinv_y_[at(i, d, D)];
    }
  constant_ = 0.5 * Dd * Nt * kLog2Pi + 0.5 * Dd * model.chol_y_.log_det() + 0.5 * fit_y +
              scale_and_prior_terms(s, Nt, c.w_variance);
  const Index lag = c.second_order ? 2 : 1;
  const Index Np = static_cast<Index>(model.x_out_.size()) / q;
  const Index rows = Np + (M_ - lag);
  double starts = 0.0;
  for (Index st : s.starts) starts += start_prior(s.X.data(), st, q, c.second_order);
  // One start-prior normaliser per sequence, the prefix's included.
  starts += static_cast<double>(s.starts.size() + 1) * (c.second_order ? qd : 0.5 * qd) * kLog2Pi;
  constant_ += c.balance * (0.5 * qd * static_cast<double>(rows) * kLog2Pi +
                            0.5 * qd * model.chol_x_.log_det() +
                            0.5 * sum_product(model.x_out_, model.kinv_xout_) + starts);
}

double GpdmPrefixObjective::operator()(std::span<const double> x_new, std::span<double> grad) {
  const GpdmState& s = m_.s_;
  const GpdmConfig& c = m_.config_;
  const Index N = s.N, D = s.D, q = s.q, M = M_;
  ERD_CHECK(static_cast<Index>(x_new.size()) == M * q, ErrorKind::kShape,
            "GPDM prefix: ", x_new.size(), " latent values, expected ", M * q);
  const bool want = !grad.empty();
  double L = constant_;

  // Observation GP: fixed rows are the training latents.
  const KernelParts obs{0.0, constrained(s.log_theta[1]), constrained(s.log_theta[0]),
                        1.0 / constrained(s.log_theta[2])};
  std::vector<double> B_rbf, C_rbf, Bk, Ck;
  kernel_blocks(obs, s.X.data(), N, x_new.data(), M, q, B_rbf, C_rbf, Bk, Ck);
  std::vector<double> ainv_z1 = m_.kinv_y_;  // A^-1 Y W
  for (Index i = 0; i < N; ++i)
    for (Index d = 0; d < D; ++d) ainv_z1[at(i, d, D)] *= s.w[static_cast<std::size_t>(d)];
  const BlockTerms ty = block_terms(m_.chol_y_, ainv_z1, Bk, Ck, y_new_, N, M, D, 1.0, want);
  L += ty.value;

  // Dynamics GP: fixed rows are the training rows, new rows come from the prefix latents.
  const Index lag = c.second_order ? 2 : 1, Qi = lag * q, Mp = M - lag;
  const Index Np = static_cast<Index>(m_.x_out_.size()) / q;
  std::vector<double> in(static_cast<std::size_t>(Mp * Qi)), out(static_cast<std::size_t>(Mp * q));
  for (Index r = 0; r < Mp; ++r) {
    const Index t = r + lag;
    for (Index l = 1; l <= lag; ++l)
      for (Index k = 0; k < q; ++k) in[at(r, (l - 1) * q + k, Qi)] = x_new[at(t - l, k, q)];
    for (Index k = 0; k < q; ++k)
      out[at(r, k, q)] = x_new[at(t, k, q)] - (c.second_order ? x_new[at(t - 1, k, q)] : 0.0);
  }
  const KernelParts dyn{constrained(s.log_alpha[0]), constrained(s.log_alpha[2]),
                        constrained(s.log_alpha[1]), 1.0 / constrained(s.log_alpha[3])};
  std::vector<double> Bx_rbf, Cx_rbf, Bx, Cx;
  kernel_blocks(dyn, m_.x_in_.data(), Np, in.data(), Mp, Qi, Bx_rbf, Cx_rbf, Bx, Cx);
  const BlockTerms tx =
      block_terms(m_.chol_x_, m_.kinv_xout_, Bx, Cx, out, Np, Mp, q, c.balance, want);
  L += tx.value;

  // The prefix's start priors.
  L += c.balance * start_prior(x_new.data(), 0, q, c.second_order);
  if (!want) return L;

  std::fill(grad.begin(), grad.end(), 0.0);
  add_kernel_input_gradient(obs, s.X.data(), N, x_new.data(), M, q, ty, B_rbf, C_rbf, grad.data());
  std::vector<double> d_in(in.size(), 0.0);
  add_kernel_input_gradient(dyn, m_.x_in_.data(), Np, in.data(), Mp, Qi, tx, Bx_rbf, Cx_rbf,
                            d_in.data());
  for (Index r = 0; r < Mp; ++r) {
    const Index t = r + lag;
    for (Index k = 0; k < q; ++k) {
      for (Index l = 1; l <= lag; ++l) grad[at(t - l, k, q)] += d_in[at(r, (l - 1) * q + k, Qi)];
      const double d_out = tx.dZ2[at(r, k, q)];
      grad[at(t, k, q)] += d_out;
      if (c.second_order) grad[at(t - 1, k, q)] -= d_out;
    }
  }
  add_start_prior_gradient(x_new.data(), 0, q, c.second_order, c.balance, grad.data());
  return L;
}

Frames Gpdm::predict(const Frames& prefix, Index n_future, GpdmConditioning mode) const {
  ERD_CHECK(!kinv_y_.empty(), ErrorKind::kInvalidArgument,
            "GPDM: predict before the fit has finished");
  const Index q = s_.q, D = s_.D;
  const std::vector<double> latents = condition(prefix, mode);
  const Index Np = static_cast<Index>(kinv_xout_.size()) / q;
  const Index Qi = config_.second_order ? 2 * q : q;
  const double a1 = constrained(s_.log_alpha[0]), a2 = constrained(s_.log_alpha[1]),
               a3 = constrained(s_.log_alpha[2]);
  std::vector<double> prev(latents.end() - q, latents.end());
  std::vector<double> prev2(latents.end() - 2 * q, latents.end() - q);
  std::vector<double> input(static_cast<std::size_t>(Qi)), k(static_cast<std::size_t>(Np)),
      step(static_cast<std::size_t>(q));
  Frames out(n_future, D);
  for (Index t = 0; t < n_future; ++t) {
    std::copy(prev.begin(), prev.end(), input.begin());
    if (config_.second_order) std::copy(prev2.begin(), prev2.end(), input.begin() + q);
    for (Index r = 0; r < Np; ++r) {
      double dotp = 0.0, d2 = 0.0;
      for (Index c = 0; c < Qi; ++c) {
        const double v = x_in_[at(r, c, Qi)];
        dotp += input[static_cast<std::size_t>(c)] * v;
        d2 += (input[static_cast<std::size_t>(c)] - v) * (input[static_cast<std::size_t>(c)] - v);
      }
      k[static_cast<std::size_t>(r)] = a1 * dotp + a3 * std::exp(-0.5 * a2 * d2);
    }
    nn::gemm<double>(false, false, 1, q, Np, 1.0, k.data(), Np, kinv_xout_.data(), q, 0.0,
                     step.data(), q);
    std::vector<double> next(static_cast<std::size_t>(q));
    for (Index c = 0; c < q; ++c)
      next[static_cast<std::size_t>(c)] =
          step[static_cast<std::size_t>(c)] +
          (config_.second_order ? prev[static_cast<std::size_t>(c)] : 0.0);
    const std::vector<double> y = decode(next);
    for (Index d = 0; d < D; ++d)
      out(t, d) =
          static_cast<float>(y[static_cast<std::size_t>(d)] + mean_[static_cast<std::size_t>(d)]);
    prev2 = prev;
    prev = next;
  }
  return out;
}

}  // namespace erd::baselines
