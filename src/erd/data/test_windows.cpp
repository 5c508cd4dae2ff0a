#include "erd/data/test_windows.h"

#include "erd/core/error.h"
#include "erd/core/numpy_random.h"

namespace erd::data {

std::vector<TestWindow> srnn_test_windows(Index t1, Index t2) {
  const Index span = kObservedFrames + kFutureFrames;
  for (const Index t : {t1, t2}) {
    ERD_CHECK(t - span > kFirstStart, ErrorKind::kInvalidArgument, "test windows: a sequence of ",
              t, " frames (25 fps) is too short; need at least ", kFirstStart + span + 1);
  }
  NumpyRandomState gen(kTestSeed);
  std::vector<TestWindow> out;
  for (Index i = 0; i < kTestWindows; ++i) {
    const int sub = i % 2 == 0 ? 1 : 2;
    const Index t = sub == 1 ? t1 : t2;
    out.push_back({sub, gen.randint(kFirstStart, t - span)});
  }
  return out;
}

}  // namespace erd::data
