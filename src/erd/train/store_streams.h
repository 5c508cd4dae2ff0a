// File: train/store_streams.h
//
// Streams of a motion store (io/motion_store.h) as the trainers see them (data/streams.h):
// a subset of its streams (one split), a subset of the dims, optionally normalised
// ((x - mean) / std with the store's statistics). Rows are read from disk for each window a
// batch needs; nothing of the corpus stays in memory.
//
//   auto store = std::make_shared<const io::MotionStore>("runs/cmu.store");
//   const data::NormStats norm = store_norm_stats(*store);
//   StoreStreams train(store, store->split(io::StoreSplit::kTrain), norm.used, &norm);
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "erd/data/normalization.h"
#include "erd/data/streams.h"
#include "erd/io/motion_store.h"

namespace erd::train {

// The store's statistics (of its training streams) with the used/ignored rule of
// data/normalization.h.
data::NormStats store_norm_stats(const io::MotionStore& store);

class StoreStreams final : public data::Streams {
 public:
  // normalize: nullptr for raw values; else its mean and std (indexed by store dim).
  StoreStreams(std::shared_ptr<const io::MotionStore> store, std::vector<Index> streams,
               std::vector<Index> dims, const data::NormStats* normalize);
  Index count() const override { return static_cast<Index>(streams_.size()); }
  Index frames(Index stream) const override;
  Index dims() const override { return static_cast<Index>(dims_.size()); }
  void read(Index stream, Index first, Index rows, float* out) const override;

 private:
  std::shared_ptr<const io::MotionStore> store_;
  std::vector<Index> streams_, dims_;
  std::optional<data::NormStats> norm_;
};

}  // namespace erd::train
