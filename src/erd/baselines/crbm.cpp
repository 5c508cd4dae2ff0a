#include "erd/baselines/crbm.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/nn/gemm.h"

namespace erd::baselines {
namespace {

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

void fill_normal(std::vector<float>& v, double scale, double shift, Rng& rng) {
  for (float& x : v) x = static_cast<float>(shift + scale * rng.normal());
}

}  // namespace

Crbm::Crbm(Index dims, CrbmConfig config, Rng& init)
    : D_(dims), H_(config.hidden), n_(config.order), config_(config) {
  ERD_CHECK(D_ > 0 && H_ > 0 && n_ > 0 && config_.batch > 0, ErrorKind::kInvalidArgument,
            "CRBM: dims, hidden units, order and batch must be positive");
  W_.resize(static_cast<std::size_t>(H_ * D_));
  A_.resize(static_cast<std::size_t>(D_ * n_ * D_));
  B_.resize(static_cast<std::size_t>(H_ * n_ * D_));
  b_.resize(static_cast<std::size_t>(D_));
  c_.resize(static_cast<std::size_t>(H_));
  fill_normal(W_, 0.01, 0.0, init);
  fill_normal(A_, 0.01, 0.0, init);
  fill_normal(B_, 0.01, 0.0, init);
  fill_normal(b_, 0.01, 0.0, init);
  fill_normal(c_, 0.01, -1.0, init);
  dW_.assign(W_.size(), 0.0f);
  dA_.assign(A_.size(), 0.0f);
  dB_.assign(B_.size(), 0.0f);
  db_.assign(b_.size(), 0.0f);
  dc_.assign(c_.size(), 0.0f);
}

void Crbm::dynamic_biases(const float* history, float* b_hat, float* c_hat) const {
  std::copy(b_.begin(), b_.end(), b_hat);
  std::copy(c_.begin(), c_.end(), c_hat);
  nn::gemm<float>(false, true, 1, D_, n_ * D_, 1.0f, history, n_ * D_, A_.data(), n_ * D_, 1.0f,
                  b_hat, D_);
  nn::gemm<float>(false, true, 1, H_, n_ * D_, 1.0f, history, n_ * D_, B_.data(), n_ * D_, 1.0f,
                  c_hat, H_);
}

void Crbm::hidden_probabilities(const float* v, const float* c_hat, float* p) const {
  std::copy(c_hat, c_hat + H_, p);
  nn::gemm<float>(false, true, 1, H_, D_, 1.0f, v, D_, W_.data(), D_, 1.0f, p, H_);
  for (Index j = 0; j < H_; ++j) p[j] = sigmoid(p[j]);
}

void Crbm::set_training_data(const std::vector<Frames>& sequences, Rng& shuffle) {
  ERD_CHECK(!sequences.empty(), ErrorKind::kInvalidArgument, "CRBM: no training sequences");
  Index rows = 0;
  for (const auto& s : sequences) {
    ERD_CHECK(s.cols() == D_, ErrorKind::kShape, "CRBM: a sequence has ", s.cols(),
              " dims, the model ", D_);
    rows += s.rows();
  }
  data_ = Frames(rows, D_);
  cases_.clear();
  Index at = 0;
  for (const auto& s : sequences) {
    for (Index t = 0; t < s.rows(); ++t) {
      std::copy(s.row(t).begin(), s.row(t).end(), data_.row(at + t).begin());
      if (t >= n_) cases_.push_back(at + t);  // its history stays inside the sequence
    }
    at += s.rows();
  }
  ERD_CHECK(!cases_.empty(), ErrorKind::kInvalidArgument,
            "CRBM: no sequence is longer than the order ", n_);
  for (Index i = static_cast<Index>(cases_.size()) - 1; i > 0; --i) {
    std::swap(cases_[i],
              cases_[static_cast<Index>(shuffle.below(static_cast<std::uint64_t>(i + 1)))]);
  }
}

double Crbm::train_epoch(Index epoch, Rng& sample) {
  ERD_CHECK(!cases_.empty(), ErrorKind::kInvalidArgument,
            "CRBM: train_epoch before set_training_data");
  const Index nD = n_ * D_;
  const float mom =
      epoch >= config_.momentum_from_epoch ? static_cast<float>(config_.momentum) : 0.0f;
  const auto eps = static_cast<float>(config_.learning_rate);
  const auto decay = static_cast<float>(config_.weight_decay);
  double error = 0.0;
  std::vector<float> v, hist, bh, ch, hp, hs, vn, pn, dv, dh, GW, GA, GB;
  for (Index start = 0; start < static_cast<Index>(cases_.size()); start += config_.batch) {
    const Index m = std::min<Index>(config_.batch, static_cast<Index>(cases_.size()) - start);
    v.resize(static_cast<std::size_t>(m * D_));
    hist.resize(static_cast<std::size_t>(m * nD));
    for (Index r = 0; r < m; ++r) {
      const Index t = cases_[start + r];
      std::copy(data_.row(t).begin(), data_.row(t).end(), v.begin() + r * D_);
      for (Index k = 1; k <= n_; ++k) {
        std::copy(data_.row(t - k).begin(), data_.row(t - k).end(),
                  hist.begin() + r * nD + (k - 1) * D_);
      }
    }
    // Dynamic biases for the batch: b^ = b + hist A^T, c^ = c + hist B^T.
    bh.resize(static_cast<std::size_t>(m * D_));
    ch.resize(static_cast<std::size_t>(m * H_));
    for (Index r = 0; r < m; ++r) {
      std::copy(b_.begin(), b_.end(), bh.begin() + r * D_);
      std::copy(c_.begin(), c_.end(), ch.begin() + r * H_);
    }
    nn::gemm<float>(false, true, m, D_, nD, 1.0f, hist.data(), nD, A_.data(), nD, 1.0f, bh.data(),
                    D_);
    nn::gemm<float>(false, true, m, H_, nD, 1.0f, hist.data(), nD, B_.data(), nD, 1.0f, ch.data(),
                    H_);
    // Positive phase: probabilities, then binary samples.
    hp = ch;
    nn::gemm<float>(false, true, m, H_, D_, 1.0f, v.data(), D_, W_.data(), D_, 1.0f, hp.data(), H_);
    hs.resize(hp.size());
    for (std::size_t k = 0; k < hp.size(); ++k) {
      hp[k] = sigmoid(hp[k]);
      hs[k] = sample.uniform() < hp[k] ? 1.0f : 0.0f;
    }
    // Negative phase: mean visibles, hidden probabilities.
    vn = bh;
    nn::gemm<float>(false, false, m, D_, H_, 1.0f, hs.data(), H_, W_.data(), D_, 1.0f, vn.data(),
                    D_);
    pn = ch;
    nn::gemm<float>(false, true, m, H_, D_, 1.0f, vn.data(), D_, W_.data(), D_, 1.0f, pn.data(),
                    H_);
    for (float& x : pn) x = sigmoid(x);
    // Statistics, averaged over the m cases of this batch.
    dv.resize(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      dv[k] = v[k] - vn[k];
      error += static_cast<double>(dv[k]) * dv[k];
    }
    dh.resize(hs.size());
    for (std::size_t k = 0; k < hs.size(); ++k) dh[k] = hs[k] - pn[k];
    const float inv = 1.0f / static_cast<float>(m);
    GW.assign(W_.size(), 0.0f);
    nn::gemm<float>(true, false, H_, D_, m, inv, hs.data(), H_, v.data(), D_, 0.0f, GW.data(), D_);
    nn::gemm<float>(true, false, H_, D_, m, -inv, pn.data(), H_, vn.data(), D_, 1.0f, GW.data(),
                    D_);
    GA.assign(A_.size(), 0.0f);
    nn::gemm<float>(true, false, D_, nD, m, inv, dv.data(), D_, hist.data(), nD, 0.0f, GA.data(),
                    nD);
    GB.assign(B_.size(), 0.0f);
    nn::gemm<float>(true, false, H_, nD, m, inv, dh.data(), H_, hist.data(), nD, 0.0f, GB.data(),
                    nD);
    auto update = [&](std::vector<float>& p, std::vector<float>& d, const std::vector<float>& g,
                      float wd) {
      for (std::size_t k = 0; k < p.size(); ++k) {
        d[k] = mom * d[k] + eps * (g[k] - wd * p[k]);
        p[k] += d[k];
      }
    };
    update(W_, dW_, GW, decay);
    update(A_, dA_, GA, decay);
    update(B_, dB_, GB, decay);
    std::vector<float> Gb(b_.size(), 0.0f), Gc(c_.size(), 0.0f);
    for (Index r = 0; r < m; ++r) {
      for (Index i = 0; i < D_; ++i) Gb[i] += inv * dv[r * D_ + i];
      for (Index j = 0; j < H_; ++j) Gc[j] += inv * dh[r * H_ + j];
    }
    update(b_, db_, Gb, 0.0f);
    update(c_, dc_, Gc, 0.0f);
  }
  return error;
}

Frames Crbm::generate(const Frames& prefix, Index n_future, Rng& rng) const {
  ERD_CHECK(prefix.cols() == D_ && prefix.rows() >= n_, ErrorKind::kShape,
            "CRBM generate: prefix is ", prefix.rows(), "x", prefix.cols(), ", needs at least ", n_,
            " frames of ", D_, " dims");
  Frames seq(n_ + n_future, D_);
  for (Index k = 0; k < n_; ++k) {
    const auto src = prefix.row(prefix.rows() - n_ + k);
    std::copy(src.begin(), src.end(), seq.row(k).begin());
  }
  std::vector<float> hist(static_cast<std::size_t>(n_ * D_)), bh(static_cast<std::size_t>(D_)),
      ch(static_cast<std::size_t>(H_)), v(static_cast<std::size_t>(D_)),
      p(static_cast<std::size_t>(H_)), h(static_cast<std::size_t>(H_));
  for (Index t = n_; t < n_ + n_future; ++t) {
    for (Index k = 1; k <= n_; ++k)
      std::copy(seq.row(t - k).begin(), seq.row(t - k).end(), hist.begin() + (k - 1) * D_);
    dynamic_biases(hist.data(), bh.data(), ch.data());
    for (Index i = 0; i < D_; ++i) v[i] = seq(t - 1, i) + static_cast<float>(0.01 * rng.normal());
    for (Index it = 0; it < config_.gibbs; ++it) {
      hidden_probabilities(v.data(), ch.data(), p.data());
      for (Index j = 0; j < H_; ++j) h[j] = rng.uniform() < p[j] ? 1.0f : 0.0f;
      std::copy(bh.begin(), bh.end(), v.begin());
      nn::gemm<float>(false, false, 1, D_, H_, 1.0f, h.data(), H_, W_.data(), D_, 1.0f, v.data(),
                      D_);
    }
    // Mean-field step with the last probabilities (the last sampled h is discarded).
    std::copy(bh.begin(), bh.end(), v.begin());
    nn::gemm<float>(false, false, 1, D_, H_, 1.0f, p.data(), H_, W_.data(), D_, 1.0f, v.data(), D_);
    std::copy(v.begin(), v.end(), seq.row(t).begin());
  }
  return seq.slice_rows(n_, n_future);
}

}  // namespace erd::baselines
