// File: data/streams.h
//
// The motion streams a trainer cuts windows from, seen through one narrow interface so that
// they need not be in memory: `MemoryStreams` holds them (Human3.6M, 100 MB), a store view
// (train/store_streams.h) reads each window's rows from disk when a batch needs them, so
// memory does not grow with the corpus. Streams are [frames, dims] float rows as the model
// sees them (normalised and cut to the used dims, or raw, as the trainer expects).
//
//   const data::MemoryStreams streams(data::normalized_streams(set));
//   std::vector<float> rows(10 * streams.dims());
//   streams.read(0, 16, 10, rows.data());   // frames 16 .. 25 of stream 0
#pragma once

#include <vector>

#include "erd/core/frames.h"

namespace erd::data {

class Streams {
 public:
  virtual ~Streams() = default;
  virtual Index count() const = 0;
  virtual Index frames(Index stream) const = 0;
  virtual Index dims() const = 0;
  // Rows [first, first + rows) of `stream` into out, row-major [rows, dims]. Safe to call
  // from several threads at once. Throws kInvalidArgument for rows outside the stream.
  virtual void read(Index stream, Index first, Index rows, float* out) const = 0;
};

class MemoryStreams final : public Streams {
 public:
  // All streams must have the same number of dims (kShape otherwise).
  explicit MemoryStreams(std::vector<Frames> streams);
  Index count() const override { return static_cast<Index>(streams_.size()); }
  Index frames(Index stream) const override;
  Index dims() const override { return dims_; }
  void read(Index stream, Index first, Index rows, float* out) const override;

 private:
  std::vector<Frames> streams_;
  Index dims_ = 0;
};

// The check every implementation of read makes, with a message naming the stream.
void check_stream_rows(const Streams& streams, Index stream, Index first, Index rows);

}  // namespace erd::data
