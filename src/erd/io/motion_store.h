// File: io/motion_store.h
//
// A motion data set on disk, read lazily: a folder holding `frames.f32` (every stream's
// frames as raw float32, little-endian, row after row, one stream after another) and
// `index.json` (format, frame rate, dims, the skeleton as a one-frame BVH text or empty for
// Human3.6M exp maps, per-dimension mean and population std of the training streams, and
// per stream its name, source file, split, first row and frame count).
//
// Building it is one streaming pass: `MotionStoreWriter::add` appends one converted motion
// at a time, so only that motion is in memory whatever the corpus size. Reading keeps the
// index (a name and a few numbers per stream) and reads a window's rows with pread, so a
// trainer's memory is bounded by its batch, not by the corpus. Written atomically: the
// frames go to a temporary file that is renamed at finish(), and index.json is written
// last (atomic_file.h); a folder without index.json is not a store.
//
//   io::MotionStoreWriter w("runs/cmu.store", {120.0, 3 + 3 * 38, skeleton_bvh});
//   w.add({"01_01", "01/01_01.bvh", io::StoreSplit::kTrain}, frames);
//   w.finish(mean, std);
//   const io::MotionStore store("runs/cmu.store");
//   store.read(0, 16, 10, rows.data());
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "erd/core/frames.h"

namespace erd::io {

enum class StoreSplit { kTrain, kTest };
std::string split_name(StoreSplit split);  // "train", "test"

struct StoreInfo {
  double fps = 0.0;
  Index dims = 0;
  std::string skeleton_bvh;  // the hierarchy with one rest frame; empty: Human3.6M layout
};

struct StoreStream {
  std::string name;    // unique within the store
  std::string source;  // the file it came from, relative to the corpus folder
  StoreSplit split = StoreSplit::kTrain;
  Index first_row = 0;  // in frames.f32
  Index frames = 0;
};

// index.json as a value: what parse_store_index reads and format_store_index writes. Parsing
// checks everything the file can get wrong by itself (format, version, kinds, ranges, streams
// back to back, statistics of `dims` finite numbers) and fails with kParse naming `source`;
// the size of frames.f32 is MotionStore's check.
struct StoreIndex {
  StoreInfo info;
  std::vector<StoreStream> streams;
  std::vector<double> mean, std;
  Index rows() const;  // total frames
};
StoreIndex parse_store_index(std::string_view text, const std::string& source);
std::string format_store_index(const StoreIndex& index);

class MotionStoreWriter {
 public:
  // Creates `folder` (kInvalidArgument if it already holds an index.json: never overwrite a
  // data set by accident) and opens the temporary frames file.
  MotionStoreWriter(std::filesystem::path folder, StoreInfo info);
  ~MotionStoreWriter();  // removes the temporary file unless finish() ran
  MotionStoreWriter(const MotionStoreWriter&) = delete;
  MotionStoreWriter& operator=(const MotionStoreWriter&) = delete;

  // Appends one stream (its first_row and frames are filled in). kShape when the dims
  // differ from info.dims, kInvalidArgument on a duplicate name or a non-finite value.
  void add(StoreStream stream, const Frames& frames);
  // Renames the frames into place and writes index.json with the statistics (`mean`, `std`
  // of the training streams, info.dims values each).
  void finish(const std::vector<double>& mean, const std::vector<double>& std);
  const std::vector<StoreStream>& streams() const { return streams_; }

 private:
  std::filesystem::path folder_;
  StoreInfo info_;
  std::vector<StoreStream> streams_;
  std::set<std::string> names_;
  int fd_ = -1;
  Index rows_ = 0;
  bool finished_ = false;
};

class MotionStore {
 public:
  // Reads index.json and checks it against the size of frames.f32; every error names the
  // file and what was expected.
  explicit MotionStore(const std::filesystem::path& folder);
  ~MotionStore();
  MotionStore(const MotionStore&) = delete;
  MotionStore& operator=(const MotionStore&) = delete;

  const std::filesystem::path& folder() const { return folder_; }
  const StoreInfo& info() const { return info_; }
  const std::vector<StoreStream>& streams() const { return streams_; }
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& std() const { return std_; }
  // The indices of the streams of one split, in store order.
  std::vector<Index> split(StoreSplit split) const;

  // Rows [first, first + rows) of stream s, raw, into out ([rows, dims]); thread-safe.
  void read(Index s, Index first, Index rows, float* out) const;
  Frames load(Index s) const;  // a whole stream

 private:
  std::filesystem::path folder_;
  StoreInfo info_;
  std::vector<StoreStream> streams_;
  std::vector<double> mean_, std_;
  int fd_ = -1;
};

inline constexpr const char* kStoreFormat = "erd-motion-store";
inline constexpr int kStoreVersion = 1;

}  // namespace erd::io
