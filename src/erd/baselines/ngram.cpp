#include "erd/baselines/ngram.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "erd/core/error.h"
#include "erd/core/parallel.h"

namespace erd::baselines {

std::vector<Index> ngram_feature_dims(const data::NormStats& stats) {
  std::vector<Index> out;
  for (Index d : stats.used) {
    if (d >= 6) out.push_back(d);
  }
  return out;
}

NGram::NGram(std::vector<Frames> sequences, std::vector<Index> feature_dims, NGramConfig config)
    : config_(config), sequences_(std::move(sequences)), feature_dims_(std::move(feature_dims)) {
  ERD_CHECK(config_.window >= 1, ErrorKind::kInvalidArgument, "n-gram: window must be >= 1, got ",
            config_.window);
  ERD_CHECK(!sequences_.empty(), ErrorKind::kInvalidArgument, "n-gram: no training sequences");
  ERD_CHECK(!feature_dims_.empty(), ErrorKind::kInvalidArgument, "n-gram: no feature dims");
  const Index dims = sequences_.front().cols();
  for (Index d : feature_dims_) {
    ERD_CHECK(d >= 0 && d < dims, ErrorKind::kInvalidArgument, "n-gram: feature dim ", d,
              " outside [0, ", dims, ")");
  }
  const Index F = static_cast<Index>(feature_dims_.size());
  Index rows = 0;
  for (const auto& s : sequences_) {
    ERD_CHECK(s.cols() == dims, ErrorKind::kShape, "n-gram: training sequences have ", s.cols(),
              " and ", dims, " dims");
    offset_.push_back(rows);
    rows += s.rows();
  }
  features_.resize(static_cast<std::size_t>(rows * F));
  for (std::size_t k = 0; k < sequences_.size(); ++k) {
    for (Index t = 0; t < sequences_[k].rows(); ++t) {
      for (Index f = 0; f < F; ++f)
        features_[(offset_[k] + t) * F + f] = sequences_[k](t, feature_dims_[f]);
    }
  }
}

Index NGram::windows() const {
  Index n = 0;
  for (const auto& s : sequences_) n += std::max<Index>(0, s.rows() - config_.window + 1);
  return n;
}

NGram::Match NGram::match(const Frames& observed, Index n_future) const {
  const Index N = config_.window;
  ERD_CHECK(observed.rows() >= N, ErrorKind::kShape, "n-gram: needs ", N, " observed frames, got ",
            observed.rows());
  ERD_CHECK(observed.cols() == sequences_.front().cols(), ErrorKind::kShape,
            "n-gram: observed frames have ", observed.cols(), " dims, the training data ",
            sequences_.front().cols());
  const Index F = static_cast<Index>(feature_dims_.size());
  const Index rows = static_cast<Index>(features_.size()) / F;
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> Z(features_.data(), rows, F);

  // frame_dist[j][r] = |q_j - z_r|^2 for the j-th compared frame q_j; a window's squared
  // distance is then sum_j frame_dist[j][start + j]. Same work as the direct form, but
  // each pass is one vectorised sweep over the feature matrix.
  std::vector<Eigen::VectorXf> frame_dist(static_cast<std::size_t>(N));
  core::parallel_for(N, [&](Index j) {
    Eigen::RowVectorXf q(F);
    for (Index f = 0; f < F; ++f) q[f] = observed(observed.rows() - N + j, feature_dims_[f]);
    frame_dist[j] = (Z.rowwise() - q).rowwise().squaredNorm();
  });

  Match best{-1, -1, std::numeric_limits<double>::infinity()};
  double best_sq = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < sequences_.size(); ++k) {
    const Index last_start = sequences_[k].rows() - N - n_future;  // continuation must fit
    for (Index s = 0; s <= last_start; ++s) {
      double sq = 0.0;
      for (Index j = 0; j < N; ++j) sq += frame_dist[j][offset_[k] + s + j];
      if (sq < best_sq) {
        best_sq = sq;
        best = {static_cast<Index>(k), s, 0.0};
      }
    }
  }
  ERD_CHECK(best.sequence >= 0, ErrorKind::kInvalidArgument, "n-gram: no training sequence has ",
            N + n_future, " frames, needed for a window of ", N, " and ", n_future,
            " future frames");
  best.distance = std::sqrt(best_sq);
  return best;
}

Frames NGram::predict(const Frames& observed, Index n_future) const {
  const Match m = match(observed, n_future);
  return sequences_[m.sequence].slice_rows(m.start + config_.window, n_future);
}

}  // namespace erd::baselines
