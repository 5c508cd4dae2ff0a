#include "erd/train/store_streams.h"

#include "erd/core/error.h"

namespace erd::train {

data::NormStats store_norm_stats(const io::MotionStore& store) {
  return data::norm_stats_from(store.mean(), store.std());
}

StoreStreams::StoreStreams(std::shared_ptr<const io::MotionStore> store, std::vector<Index> streams,
                           std::vector<Index> dims, const data::NormStats* normalize)
    : store_(std::move(store)), streams_(std::move(streams)), dims_(std::move(dims)) {
  const Index D = store_->info().dims;
  for (Index d : dims_)
    ERD_CHECK(d >= 0 && d < D, ErrorKind::kInvalidArgument, store_->folder().string(), ": dim ", d,
              " outside its ", D, " dims");
  for (Index s : streams_)
    ERD_CHECK(s >= 0 && s < static_cast<Index>(store_->streams().size()),
              ErrorKind::kInvalidArgument, store_->folder().string(), ": no stream ", s);
  if (normalize != nullptr) {
    ERD_CHECK(static_cast<Index>(normalize->mean.size()) == D, ErrorKind::kShape,
              "store streams: statistics of ", normalize->mean.size(), " dims, the store has ", D);
    norm_ = *normalize;
  }
}

Index StoreStreams::frames(Index stream) const {
  ERD_CHECK(stream >= 0 && stream < count(), ErrorKind::kInvalidArgument, "streams: no stream ",
            stream, " of ", count());
  return store_->streams()[static_cast<std::size_t>(streams_[static_cast<std::size_t>(stream)])]
      .frames;
}

void StoreStreams::read(Index stream, Index first, Index rows, float* out) const {
  data::check_stream_rows(*this, stream, first, rows);
  const Index D = store_->info().dims, K = dims();
  // One window's raw rows (at most a few hundred KB): the only data read per window.
  std::vector<float> raw(static_cast<std::size_t>(rows * D));
  store_->read(streams_[static_cast<std::size_t>(stream)], first, rows, raw.data());
  for (Index t = 0; t < rows; ++t) {
    for (Index k = 0; k < K; ++k) {
      const auto d = static_cast<std::size_t>(dims_[static_cast<std::size_t>(k)]);
      const float v = raw[static_cast<std::size_t>(t * D) + d];
      out[t * K + k] = norm_ ? static_cast<float>((v - norm_->mean[d]) / norm_->std[d]) : v;
    }
  }
}

}  // namespace erd::train
