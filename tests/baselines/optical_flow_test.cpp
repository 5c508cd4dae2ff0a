#include "erd/baselines/optical_flow.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace erd::baselines {
namespace {

// A smooth texture of blobs, moved by (dx, dy) px: a crop [3, n, n] in [-0.5, 0.5].
std::vector<float> texture(Index n, double dx, double dy) {
  std::vector<float> out(static_cast<std::size_t>(3 * n * n));
  for (Index y = 0; y < n; ++y)
    for (Index x = 0; x < n; ++x) {
      const double u = static_cast<double>(x) - dx, v = static_cast<double>(y) - dy;
      const double value =
          0.25 * std::sin(u * 0.31) * std::cos(v * 0.23) + 0.2 * std::sin((u + 2 * v) * 0.11);
      for (Index c = 0; c < 3; ++c)
        out[static_cast<std::size_t>(c * n * n + y * n + x)] = static_cast<float>(value);
    }
  return out;
}

TEST(OpticalFlow, RecoversAKnownShift) {
  const Index n = 128;
  const std::vector<float> before = texture(n, 0, 0), now = texture(n, 1.5, -0.5);
  const FlowField flow(now.data(), before.data(), n);
  const Eigen::Vector2d v = flow.velocity_at({64.0, 64.0});
  EXPECT_NEAR(v.x(), 1.5, 0.15);
  EXPECT_NEAR(v.y(), -0.5, 0.15);
}

TEST(OpticalFlow, StillImagesHaveNoMotion) {
  const Index n = 64;
  const std::vector<float> a = texture(n, 0, 0);
  const FlowField flow(a.data(), a.data(), n);
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(32, 20), Eigen::Vector2d(200, -5)})
    EXPECT_LT(flow.velocity_at(p).norm(), 0.1)
        << p.transpose();  // outside: clamped; corners: border effects
}

TEST(OpticalFlow, RejectsTinyCrops) {
  const std::vector<float> a(3 * 8 * 8, 0.0f);
  EXPECT_ANY_THROW(FlowField(a.data(), a.data(), 8));
}

}  // namespace
}  // namespace erd::baselines
