#include "erd/data/normalization.h"

#include <cmath>

#include "erd/core/error.h"

namespace erd::data {

NormStats compute_norm_stats(std::span<const Frames* const> sequences, double min_std) {
  ERD_CHECK(!sequences.empty(), ErrorKind::kInvalidArgument,
            "compute_norm_stats: no sequences given");
  const Index dims = sequences.front()->cols();
  Index count = 0;
  std::vector<double> sum(static_cast<std::size_t>(dims), 0.0);
  for (const Frames* f : sequences) {
    ERD_CHECK(f->cols() == dims, ErrorKind::kShape, "compute_norm_stats: a sequence has ",
              f->cols(), " dims, the first has ", dims);
    for (Index t = 0; t < f->rows(); ++t) {
      const auto row = f->row(t);
      for (Index d = 0; d < dims; ++d)
        sum[static_cast<std::size_t>(d)] += row[static_cast<std::size_t>(d)];
    }
    count += f->rows();
  }
  ERD_CHECK(count > 0, ErrorKind::kInvalidArgument,
            "compute_norm_stats: the sequences have no frames");
  NormStats s;
  s.mean.resize(static_cast<std::size_t>(dims));
  for (Index d = 0; d < dims; ++d)
    s.mean[static_cast<std::size_t>(d)] =
        sum[static_cast<std::size_t>(d)] / static_cast<double>(count);
  // Second pass about the mean: no cancellation, unlike E[x^2] - E[x]^2.
  std::vector<double> ss(static_cast<std::size_t>(dims), 0.0);
  for (const Frames* f : sequences) {
    for (Index t = 0; t < f->rows(); ++t) {
      const auto row = f->row(t);
      for (Index d = 0; d < dims; ++d) {
        const double x = row[static_cast<std::size_t>(d)] - s.mean[static_cast<std::size_t>(d)];
        ss[static_cast<std::size_t>(d)] += x * x;
      }
    }
  }
  std::vector<double> sd(static_cast<std::size_t>(dims));
  for (Index d = 0; d < dims; ++d)
    sd[static_cast<std::size_t>(d)] =
        std::sqrt(ss[static_cast<std::size_t>(d)] / static_cast<double>(count));
  return norm_stats_from(std::move(s.mean), sd, min_std);
}

NormStats norm_stats_from(std::vector<double> mean, const std::vector<double>& std,
                          double min_std) {
  ERD_CHECK(mean.size() == std.size(), ErrorKind::kShape, "norm_stats_from: ", mean.size(),
            " means, ", std.size(), " deviations");
  NormStats s;
  s.mean = std::move(mean);
  s.std.resize(std.size());
  for (std::size_t d = 0; d < std.size(); ++d) {
    if (!(std[d] >= min_std)) {
      s.std[d] = 1.0;
      s.ignored.push_back(static_cast<Index>(d));
    } else {
      s.std[d] = std[d];
      s.used.push_back(static_cast<Index>(d));
    }
  }
  return s;
}

void RunningMoments::add(const Frames& frames) {
  const Index dims = frames.cols(), n = frames.rows();
  if (count_ == 0 && mean_.empty()) {
    mean_.assign(static_cast<std::size_t>(dims), 0.0);
    m2_.assign(static_cast<std::size_t>(dims), 0.0);
  }
  ERD_CHECK(dims == static_cast<Index>(mean_.size()), ErrorKind::kShape, "RunningMoments: ", dims,
            " dims, the first sequence had ", mean_.size());
  if (n == 0) return;
  for (Index d = 0; d < dims; ++d) {
    double sum = 0.0;
    for (Index t = 0; t < n; ++t) sum += frames(t, d);
    const double m = sum / static_cast<double>(n);
    double m2 = 0.0;
    for (Index t = 0; t < n; ++t) m2 += (frames(t, d) - m) * (frames(t, d) - m);
    const auto k = static_cast<std::size_t>(d);
    const double na = static_cast<double>(count_), nb = static_cast<double>(n), nab = na + nb;
    const double delta = m - mean_[k];
    mean_[k] += delta * nb / nab;
    m2_[k] += m2 + delta * delta * na * nb / nab;
  }
  count_ += n;
}

std::vector<double> RunningMoments::std() const {
  ERD_CHECK(count_ > 0, ErrorKind::kInvalidArgument, "RunningMoments: no frames added");
  std::vector<double> out(m2_.size());
  for (std::size_t d = 0; d < m2_.size(); ++d)
    out[d] = std::sqrt(m2_[d] / static_cast<double>(count_));
  return out;
}

Frames normalize(const Frames& frames, const NormStats& stats) {
  ERD_CHECK(frames.cols() == static_cast<Index>(stats.mean.size()), ErrorKind::kShape,
            "normalize: frames have ", frames.cols(), " dims, the statistics ", stats.mean.size());
  const Index used = static_cast<Index>(stats.used.size());
  Frames out(frames.rows(), used);
  for (Index t = 0; t < frames.rows(); ++t) {
    for (Index k = 0; k < used; ++k) {
      const auto d = static_cast<std::size_t>(stats.used[static_cast<std::size_t>(k)]);
      out(t, k) =
          static_cast<float>((frames(t, static_cast<Index>(d)) - stats.mean[d]) / stats.std[d]);
    }
  }
  return out;
}

Frames unnormalize(const Frames& normalized, const NormStats& stats) {
  const Index used = static_cast<Index>(stats.used.size());
  ERD_CHECK(normalized.cols() == used, ErrorKind::kShape, "unnormalize: input has ",
            normalized.cols(), " dims, expected the ", used, " used dims");
  const Index dims = static_cast<Index>(stats.mean.size());
  Frames out(normalized.rows(), dims);
  for (Index t = 0; t < normalized.rows(); ++t) {
    for (Index d = 0; d < dims; ++d)
      out(t, d) = static_cast<float>(stats.mean[static_cast<std::size_t>(d)]);
    for (Index k = 0; k < used; ++k) {
      const auto d = static_cast<std::size_t>(stats.used[static_cast<std::size_t>(k)]);
      out(t, static_cast<Index>(d)) =
          static_cast<float>(normalized(t, k) * stats.std[d] + stats.mean[d]);
    }
  }
  return out;
}

}  // namespace erd::data
