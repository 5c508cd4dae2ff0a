#include "erd/data/streams.h"

#include <algorithm>

#include "erd/core/error.h"

namespace erd::data {

MemoryStreams::MemoryStreams(std::vector<Frames> streams) : streams_(std::move(streams)) {
  if (!streams_.empty()) dims_ = streams_.front().cols();
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    ERD_CHECK(streams_[s].cols() == dims_, ErrorKind::kShape, "streams: stream ", s, " has ",
              streams_[s].cols(), " dims, stream 0 has ", dims_);
  }
}

Index MemoryStreams::frames(Index stream) const {
  ERD_CHECK(stream >= 0 && stream < count(), ErrorKind::kInvalidArgument, "streams: no stream ",
            stream, " of ", count());
  return streams_[static_cast<std::size_t>(stream)].rows();
}

void MemoryStreams::read(Index stream, Index first, Index rows, float* out) const {
  check_stream_rows(*this, stream, first, rows);
  const auto values = streams_[static_cast<std::size_t>(stream)].values();
  std::copy_n(values.begin() + first * dims_, rows * dims_, out);
}

void check_stream_rows(const Streams& streams, Index stream, Index first, Index rows) {
  ERD_CHECK(stream >= 0 && stream < streams.count(), ErrorKind::kInvalidArgument,
            "streams: no stream ", stream, " of ", streams.count());
  const Index n = streams.frames(stream);
  ERD_CHECK(first >= 0 && rows >= 0 && first + rows <= n, ErrorKind::kInvalidArgument,
            "streams: rows [", first, ", ", first + rows, ") outside stream ", stream, " of ", n,
            " frames");
}

}  // namespace erd::data
