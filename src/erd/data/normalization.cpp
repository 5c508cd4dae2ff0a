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
  s.std.resize(static_cast<std::size_t>(dims));
  for (Index d = 0; d < dims; ++d) {
    const double sd = std::sqrt(ss[static_cast<std::size_t>(d)] / static_cast<double>(count));
    if (sd < min_std) {
      s.std[static_cast<std::size_t>(d)] = 1.0;
      s.ignored.push_back(d);
    } else {
      s.std[static_cast<std::size_t>(d)] = sd;
      s.used.push_back(d);
    }
  }
  return s;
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
