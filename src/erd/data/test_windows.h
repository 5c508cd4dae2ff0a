// File: data/test_windows.h
//
// The test windows of the standard Human3.6M protocol, the "SRNN seeds" (protocol.md 2):
// for each action, a fresh numpy RandomState(1234567890) draws 8 window starts, alternating
// between subject 5's sub-action 1 and 2 (sub-action 1 first), each start
// randint(16, T - 150) on the 25 fps sequence of that sub-action. A window observes frames
// s .. s+49 and scores frames s+50 .. s+149.
//
//   auto w = srnn_test_windows(1500, 1261);   // walking: starts 1087 955 1145 332 660 304 201 54
#pragma once

#include <vector>

#include "erd/core/types.h"

namespace erd::data {

inline constexpr Index kObservedFrames = 50;
inline constexpr Index kFutureFrames = 100;
inline constexpr Index kTestWindows = 8;
inline constexpr unsigned kTestSeed = 1234567890u;
// The first start the sampler may draw (the reference skips the first 16 frames).
inline constexpr Index kFirstStart = 16;

struct TestWindow {
  int subaction;  // 1 or 2
  Index start;    // first observed 25 fps frame
};

// t1, t2: 25 fps lengths of sub-actions 1 and 2. Throws kInvalidArgument when a sequence is
// shorter than kFirstStart + observed + future + 1 frames.
std::vector<TestWindow> srnn_test_windows(Index t1, Index t2);

}  // namespace erd::data
