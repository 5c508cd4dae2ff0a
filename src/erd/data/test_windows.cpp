#include "erd/data/test_windows.h"

#include "erd/core/error.h"
#include "erd/core/numpy_random.h"

namespace erd::data {
namespace {

constexpr Index kSpan = kObservedFrames + kFutureFrames;

void check_lengths(Index t1, Index t2) {
  for (const Index t : {t1, t2}) {
    ERD_CHECK(t - kSpan > kFirstStart, ErrorKind::kInvalidArgument, "test windows: a sequence of ",
              t, " frames (25 fps) is too short; need at least ", kFirstStart + kSpan + 1);
  }
}

}  // namespace

std::vector<TestWindow> srnn_test_windows(Index t1, Index t2, Index count) {
  ERD_CHECK(count > 0 && count % 2 == 0, ErrorKind::kInvalidArgument, "test windows: ", count,
            " windows; expected a positive even number (they alternate between sub-actions)");
  check_lengths(t1, t2);
  NumpyRandomState gen(kTestSeed);
  std::vector<TestWindow> out;
  out.reserve(static_cast<std::size_t>(count));
  for (Index i = 0; i < count; ++i) {
    const int sub = i % 2 == 0 ? 1 : 2;
    const Index t = sub == 1 ? t1 : t2;
    out.push_back({sub, gen.randint(kFirstStart, t - kSpan)});
  }
  return out;
}

std::vector<TestWindow> all_test_windows(Index t1, Index t2, Index stride) {
  ERD_CHECK(stride >= 1, ErrorKind::kInvalidArgument, "test windows: stride ", stride,
            "; expected at least 1");
  check_lengths(t1, t2);
  std::vector<TestWindow> out;
  for (int sub = 1; sub <= 2; ++sub) {
    const Index t = sub == 1 ? t1 : t2;
    for (Index s = kFirstStart; s < t - kSpan; s += stride) out.push_back({sub, s});
  }
  return out;
}

}  // namespace erd::data
