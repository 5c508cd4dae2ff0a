// File: data/motion.h
//
// The motion representation the rest of the code shares: a [frames x dims] matrix, its
// frame rate, the skeleton the dims belong to, and a name for messages ("S5/walking_1").
// For Human3.6M the dims are the 99 of docs/spec/protocol.md 1.2 and the raw rate is 50 fps.
#pragma once

#include <string>

#include "erd/core/error.h"
#include "erd/core/frames.h"
#include "erd/kinematics/skeleton.h"

namespace erd::data {

struct Motion {
  Frames frames;
  double fps = 0.0;
  const kinematics::Skeleton* skeleton = nullptr;
  std::string name;
};

// Keeps frames phase, phase + step, phase + 2 step, ...: the literature's 50 -> 25 fps is
// step 2, phase 0 ("even", the only stream the test uses); phase 1 is the "odd" stream
// that SRNN also trains on (docs/spec/protocol.md 1.3). n frames give ceil((n - phase) / step).
inline Motion subsample(const Motion& in, Index step = 2, Index phase = 0) {
  ERD_CHECK(step >= 1 && phase >= 0 && phase < step, ErrorKind::kInvalidArgument,
            "subsample: need step >= 1 and 0 <= phase < step, got step ", step, ", phase ", phase);
  const Index rows = in.frames.rows() > phase ? (in.frames.rows() - phase + step - 1) / step : 0;
  Frames out(rows, in.frames.cols());
  for (Index r = 0; r < rows; ++r) {
    const auto src = in.frames.row(phase + r * step);
    std::copy(src.begin(), src.end(), out.row(r).begin());
  }
  std::string name = in.name;
  if (step > 1) name += phase == 0 ? " (even)" : " (phase " + std::to_string(phase) + ")";
  return Motion{std::move(out), in.fps / static_cast<double>(step), in.skeleton, std::move(name)};
}

}  // namespace erd::data
