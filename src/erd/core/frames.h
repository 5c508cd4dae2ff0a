// File: core/frames.h
//
// A motion as the rest of the code shares it: a row-major [frames x dims] float matrix.
// Row t is one frame; for Human3.6M a frame has 99 dims (docs/spec/protocol.md 1.2). Kept in float
// because the reference stores the data set in float32; every reduction over frames is
// accumulated in double by the code that does it.
#pragma once

#include <span>
#include <vector>

#include "erd/core/error.h"
#include "erd/core/memory.h"
#include "erd/core/types.h"

namespace erd {

using FloatBuffer = std::vector<float, core::PopulatingAllocator<float>>;

class Frames {
 public:
  Frames() = default;
  Frames(Index rows, Index cols, float fill = 0.0f)
      : rows_(rows), cols_(cols), values_(checked_size(rows, cols), fill) {}
  Frames(Index rows, Index cols, FloatBuffer values)
      : rows_(rows), cols_(cols), values_(std::move(values)) {
    ERD_CHECK(values_.size() == checked_size(rows, cols), ErrorKind::kShape,
              "Frames: ", values_.size(), " values, expected ", rows, "*", cols);
  }
  Frames(Index rows, Index cols, const std::vector<float>& values)
      : rows_(rows), cols_(cols), values_(values.begin(), values.end()) {
    ERD_CHECK(values_.size() == checked_size(rows, cols), ErrorKind::kShape,
              "Frames: ", values_.size(), " values, expected ", rows, "*", cols);
  }

  Index rows() const { return rows_; }
  Index cols() const { return cols_; }
  bool empty() const { return rows_ == 0; }

  float& operator()(Index r, Index c) { return values_[static_cast<std::size_t>(r * cols_ + c)]; }
  float operator()(Index r, Index c) const {
    return values_[static_cast<std::size_t>(r * cols_ + c)];
  }
  std::span<float> row(Index r) {
    return {values_.data() + r * cols_, static_cast<std::size_t>(cols_)};
  }
  std::span<const float> row(Index r) const {
    return {values_.data() + r * cols_, static_cast<std::size_t>(cols_)};
  }
  std::span<float> values() { return values_; }
  std::span<const float> values() const { return values_; }

  // Rows [first, first + count) as a new matrix.
  Frames slice_rows(Index first, Index count) const;

  bool operator==(const Frames&) const = default;

 private:
  static std::size_t checked_size(Index rows, Index cols) {
    ERD_CHECK(rows >= 0 && cols >= 0, ErrorKind::kShape, "Frames: negative shape ", rows, "x",
              cols);
    return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  }

  Index rows_ = 0;
  Index cols_ = 0;
  FloatBuffer values_;
};

inline Frames Frames::slice_rows(Index first, Index count) const {
  ERD_CHECK(first >= 0 && count >= 0 && first + count <= rows_, ErrorKind::kShape,
            "Frames::slice_rows: rows [", first, ", ", first + count, ") outside [0, ", rows_, ")");
  auto begin = values_.begin() + first * cols_;
  return Frames(count, cols_, FloatBuffer(begin, begin + count * cols_));
}

}  // namespace erd
