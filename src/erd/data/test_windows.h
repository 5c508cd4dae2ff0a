// File: data/test_windows.h
//
// The test windows of the Human3.6M motion-prediction protocols (docs/spec/protocol.md 2), on
// subject 5's two sub-actions of one action at 25 fps. A window observes frames s .. s+49 and
// scores frames s+50 .. s+149.
//
// - "srnn8", the standard (Martinez; SRNN seeds): a fresh numpy RandomState(1234567890) per
//   action draws 8 starts alternating between sub-action 1 and 2 (sub-action 1 first), each
//   randint(16, T - 150) on the length T of that sub-action.
// - "w256" (HisRepItself, `utils/data_utils.py`, find_indices_256): the same stream continued
//   to 128 draws per sub-action, 256 windows; its first 8 are the srnn8 windows.
// - "all": every start of the sampler's range [16, T - 150) with a stride, sub-action 1 then
//   2. It is the population the two random protocols sample, so their means estimate its mean.
//
//   auto w = srnn_test_windows(1500, 1261);   // walking: starts 1087 955 1145 332 660 304 201 54
#pragma once

#include <vector>

#include "erd/core/types.h"

namespace erd::data {

inline constexpr Index kObservedFrames = 50;
inline constexpr Index kFutureFrames = 100;
inline constexpr Index kTestWindows = 8;
inline constexpr Index kW256Windows = 256;
inline constexpr unsigned kTestSeed = 1234567890u;
// The first start the sampler may draw (the reference skips the first 16 frames).
inline constexpr Index kFirstStart = 16;

struct TestWindow {
  int subaction;  // 1 or 2
  Index start;    // first observed 25 fps frame
};

// t1, t2: 25 fps lengths of sub-actions 1 and 2. `count` windows of the seeded stream
// (kTestWindows: srnn8, kW256Windows: w256); count must be even and positive. Throws
// kInvalidArgument when a sequence is shorter than kFirstStart + observed + future + 1 frames.
std::vector<TestWindow> srnn_test_windows(Index t1, Index t2, Index count = kTestWindows);

// Every start s = 16, 16 + stride, ... < T - 150 of sub-action 1, then of sub-action 2.
// stride >= 1; the same length check as srnn_test_windows.
std::vector<TestWindow> all_test_windows(Index t1, Index t2, Index stride);

}  // namespace erd::data
