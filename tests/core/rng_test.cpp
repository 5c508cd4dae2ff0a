#include "erd/core/rng.h"

#include <cmath>

#include <gtest/gtest.h>

namespace erd {
namespace {

TEST(Rng, MatchesThePcg32ReferenceStream) {
  // pcg32-global demo: pcg32_srandom(42, 54) -> 0xa15c02b7 0x7b47f409 0xba1d3330 ...
  Rng rng(42, 54);
  EXPECT_EQ(rng.next32(), 0xa15c02b7u);
  EXPECT_EQ(rng.next32(), 0x7b47f409u);
  EXPECT_EQ(rng.next32(), 0xba1d3330u);
}

TEST(Rng, SplitStreamsAreReproducibleAndDistinct) {
  const Rng root(7);
  Rng a1 = root.split("init"), a2 = root.split("init"), b = root.split("noise");
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a1.next32(), a2.next32());
  EXPECT_NE(root.split("init").next32(), b.next32());
}

TEST(Rng, SamplersHaveTheRightMoments) {
  Rng rng(3);
  double s = 0, s2 = 0, u = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    s += z;
    s2 += z * z;
    u += rng.uniform();
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
  EXPECT_NEAR(u / n, 0.5, 0.005);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(rng.below(7), 7u);
}

}  // namespace
}  // namespace erd
