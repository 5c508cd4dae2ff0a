#include "erd/baselines/viterbi.h"

#include <cmath>

#include <gtest/gtest.h>

namespace erd::baselines {
namespace {

// A 2 x 2 grid (cells 0 1 / 2 3), three frames. The detector flickers: frame 1 peaks at cell 3
// (a left/right swap, say) while frames 0 and 2 peak at cell 0.
std::vector<float> flicker() {
  return {0.9f, 0.1f, 0.1f, 0.1f,  //
          0.4f, 0.1f, 0.1f, 0.6f,  //
          0.9f, 0.1f, 0.1f, 0.1f};
}

TEST(Viterbi, FollowsTheDetectorWithoutASmoothnessTerm) {
  const auto maps = flicker();
  EXPECT_EQ(viterbi_cells(maps.data(), 3, 2, 0.0), (std::vector<Index>{0, 3, 0}));
}

TEST(Viterbi, ASmoothnessTermRemovesTheFlickerWhenItOutweighsTheUnaryGain) {
  const auto maps = flicker();
  // Staying at 0 costs log(0.6 / 0.4) = 0.405 of unary at frame 1; jumping to 3 and back
  // costs 2 sqrt(2) lambda. The switch is at lambda = 0.405 / 2.83 = 0.143.
  EXPECT_EQ(viterbi_cells(maps.data(), 3, 2, 0.13), (std::vector<Index>{0, 3, 0}));
  EXPECT_EQ(viterbi_cells(maps.data(), 3, 2, 0.16), (std::vector<Index>{0, 0, 0}));
}

TEST(Viterbi, MatchesExhaustiveSearchOnARandomClip) {
  // 3 x 3 grid, 4 frames: 9^4 = 6561 paths, all scored directly.
  std::vector<float> maps(4 * 9);
  unsigned s = 7;
  for (float& v : maps) {
    s = s * 1103515245u + 12345u;
    v = static_cast<float>((s >> 8) % 1000) / 1000.0f;
  }
  const double lambda = 0.3;
  auto score = [&](const std::vector<Index>& p) {
    double v = 0;
    for (Index t = 0; t < 4; ++t) {
      v += std::log(std::max<double>(maps[t * 9 + p[t]], 1e-3));
      if (t > 0)
        v -= lambda * std::hypot(static_cast<double>(p[t] % 3 - p[t - 1] % 3),
                                 static_cast<double>(p[t] / 3 - p[t - 1] / 3));
    }
    return v;
  };
  double best = -1e300;
  for (Index k = 0; k < 6561; ++k) {
    const std::vector<Index> p = {k % 9, (k / 9) % 9, (k / 81) % 9, k / 729};
    best = std::max(best, score(p));
  }
  const std::vector<Index> found = viterbi_cells(maps.data(), 4, 3, lambda);
  EXPECT_NEAR(score(found), best, 1e-12);
}

}  // namespace
}  // namespace erd::baselines
