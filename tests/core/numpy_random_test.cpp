#include "erd/core/numpy_random.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd {
namespace {

TEST(NumpyRandomState, RawStreamMatchesMt19937ReferenceOutputs) {
  // docs/spec/protocol.md 2.3: the first outputs of MT19937 seeded with 1234567890.
  NumpyRandomState gen(1234567890u);
  for (std::uint32_t expected : {2657703298u, 1462474751u, 2541004134u, 640082991u, 3816866956u}) {
    EXPECT_EQ(gen.next32(), expected);
  }
}

TEST(NumpyRandomState, RandintFollowsTheWorkedWalkingTrace) {
  // Four draws rejected/accepted by the mask 2047 give 1087, then 955 (docs/spec/protocol.md 2.3).
  NumpyRandomState gen(1234567890u);
  EXPECT_EQ(gen.randint(16, 1350), 1087);
  EXPECT_EQ(gen.randint(16, 1111), 955);
}

TEST(NumpyRandomState, RangeZeroReturnsLowWithoutDrawing) {
  NumpyRandomState a(1234567890u);
  NumpyRandomState b(1234567890u);
  EXPECT_EQ(a.randint(5, 6), 5);
  EXPECT_EQ(a.next32(), b.next32());
}

TEST(NumpyRandomState, EmptyRangeIsAnError) {
  NumpyRandomState gen(1u);
  EXPECT_THROW(gen.randint(3, 3), Error);
  EXPECT_THROW(gen.randint(4, 3), Error);
}

TEST(NumpyRandomState, ReproducesNumpyOnOneStreamOfMixedRanges) {
  // Fixture written by tools/reference/numpy_randint.py with numpy's RandomState.
  std::ifstream in(std::string(ERD_SOURCE_DIR) + "/tests/fixtures/numpy_randint.txt");
  ASSERT_TRUE(in) << "fixture missing";
  NumpyRandomState gen(1234567890u);
  std::string line;
  int checked = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::int64_t low = 0, high = 0, value = 0;
    fields >> low >> high >> value;
    ASSERT_EQ(gen.randint(low, high), value)
        << "randint(" << low << ", " << high << ") at case " << checked;
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

}  // namespace
}  // namespace erd
