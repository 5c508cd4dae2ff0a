#include "erd/core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace erd::core {
namespace {

TEST(ParallelFor, VisitsEveryItemExactlyOnce) {
  set_threads(2);
  std::vector<std::atomic<int>> hits(1000);
  parallel_for(1000, [&](Index i) { ++hits[static_cast<std::size_t>(i)]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  set_threads(1);
}

TEST(ParallelFor, RethrowsTheErrorOfAnItem) {
  set_threads(2);
  EXPECT_THROW(parallel_for(100,
                            [](Index i) {
                              if (i == 37) throw std::runtime_error("item 37");
                            }),
               std::runtime_error);
  set_threads(1);
}

TEST(ParallelFor, ZeroItemsDoNothing) {
  int calls = 0;
  parallel_for(0, [&](Index) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace erd::core
