#include "erd/data/test_windows.h"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/data/h36m.h"

#include "tests/test_util.h"

namespace erd::data {
namespace {

struct Row {
  const char* action;
  Index t1, t2;
  Index starts[8];
};

// docs/spec/protocol.md section 3, computed there with numpy on the project's copy of the data.
constexpr Row kTable[] = {
    {"walking", 1500, 1261, {1087, 955, 1145, 332, 660, 304, 201, 54}},
    {"eating", 1638, 1166, {1426, 374, 1087, 156, 1329, 955, 1145, 332}},
    {"smoking", 1601, 1711, {1426, 1398, 1087, 1180, 1329, 955, 1145, 332}},
    {"greeting", 737, 1600, {402, 1398, 63, 1180, 305, 955, 121, 332}},
    {"phoning", 1639, 1043, {1426, 374, 1087, 156, 1329, 121, 332, 414}},
    {"posing", 1123, 943, {402, 374, 63, 156, 835, 305, 955, 121}},
    {"purchases", 1240, 1562, {1087, 1180, 955, 1145, 332, 660, 304, 201}},
    {"sitting", 1969, 1939, {1426, 1398, 1087, 1180, 1329, 955, 1145, 332}},
    {"takingphoto", 1663, 1391, {1426, 1087, 1180, 955, 1145, 332, 1438, 660}},
    {"walkingdog", 969, 1068, {402, 374, 63, 156, 305, 121, 332, 414}},
    {"walkingtogether", 1508, 1492, {1087, 1180, 1329, 955, 1145, 332, 660, 304}},
};

TEST(SrnnTestWindows, ReproduceTheStartIndexTableFromTheLengths) {
  for (const Row& r : kTable) {
    const auto w = srnn_test_windows(r.t1, r.t2);
    ASSERT_EQ(w.size(), 8u);
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(w[i].subaction, i % 2 == 0 ? 1 : 2) << r.action;
      EXPECT_EQ(w[i].start, r.starts[i]) << r.action << " window " << i;
    }
  }
}

TEST(SrnnTestWindows, RejectSequencesTooShortForAWindow) {
  EXPECT_THROW(srnn_test_windows(166, 1000), Error);
  EXPECT_NO_THROW(srnn_test_windows(167, 167));
}

TEST(SrnnTestWindows, RejectAnOddOrEmptyCount) {
  EXPECT_THROW(srnn_test_windows(1500, 1261, 7), Error);
  EXPECT_THROW(srnn_test_windows(1500, 1261, 0), Error);
}

// tests/fixtures/w256_starts.txt, written by tools/reference/w256_starts.py with numpy.
TEST(W256TestWindows, ReproduceTheReferenceStartsForEveryTestableAction) {
  std::ifstream in(std::string(ERD_SOURCE_DIR) + "/tests/fixtures/w256_starts.txt");
  ASSERT_TRUE(in) << "missing fixture";
  std::string line;
  int actions = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string action;
    Index t1 = 0, t2 = 0;
    fields >> action >> t1 >> t2;
    const auto w = srnn_test_windows(t1, t2, kW256Windows);
    ASSERT_EQ(w.size(), 256u);
    for (Index i = 0; i < 256; ++i) {
      Index expected = -1;
      fields >> expected;
      EXPECT_EQ(w[i].start, expected) << action << " window " << i;
      EXPECT_EQ(w[i].subaction, i % 2 == 0 ? 1 : 2);
    }
    ++actions;
  }
  EXPECT_EQ(actions, 11);
}

TEST(W256TestWindows, BeginWithTheEightStandardWindows) {
  for (const Row& r : kTable) {
    const auto w = srnn_test_windows(r.t1, r.t2, kW256Windows);
    for (int i = 0; i < 8; ++i) EXPECT_EQ(w[i].start, r.starts[i]) << r.action;
  }
}

TEST(AllTestWindows, CoverTheSamplersRangeWithTheStride) {
  // Range [16, T - 150): T = 170 gives starts 16..19, T = 168 gives 16, 17.
  const auto w = all_test_windows(170, 168, 1);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(w[0].start, 16);
  EXPECT_EQ(w[3].start, 19);
  EXPECT_EQ(w[3].subaction, 1);
  EXPECT_EQ(w[4].subaction, 2);
  EXPECT_EQ(w[5].start, 17);
  const auto strided = all_test_windows(1500, 1261, 10);
  // (1350 - 16) / 10 rounded up = 134 and (1111 - 16) / 10 rounded up = 110.
  EXPECT_EQ(strided.size(), 134u + 110u);
  for (const auto& x : strided) {
    EXPECT_LT(x.start, (x.subaction == 1 ? 1500 : 1261) - 150);
    EXPECT_EQ((x.start - 16) % 10, 0);
  }
  EXPECT_THROW(all_test_windows(1500, 1261, 0), Error);
  EXPECT_THROW(all_test_windows(166, 1261, 1), Error);
}

TEST(SrnnTestWindows, MatchTheTableOnTheRealData) {
  ERD_REQUIRE_DATA(dir);
  const H36mDataset d(dir);
  for (const Row& r : kTable) {
    const Index t1 = subsample(d.load({5, r.action, 1})).frames.rows();
    const Index t2 = subsample(d.load({5, r.action, 2})).frames.rows();
    EXPECT_EQ(t1, r.t1) << r.action;
    EXPECT_EQ(t2, r.t2) << r.action;
  }
}

}  // namespace
}  // namespace erd::data
