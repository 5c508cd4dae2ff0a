#include "erd/io/half.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "erd/io/safetensors.h"

namespace erd::io {
namespace {

TEST(Half, EncodesKnownValuesAndRoundsTiesToEven) {
  EXPECT_EQ(float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(float_to_half(-2.0f), 0xc000);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);             // largest half
  EXPECT_EQ(float_to_half(65519.0f), 0x7bff);             // still rounds down
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);             // rounds to infinity
  EXPECT_EQ(float_to_half(0x1p-24f), 0x0001);             // smallest subnormal
  EXPECT_EQ(float_to_half(0x1p-25f), 0x0000);             // tie: to even (zero)
  EXPECT_EQ(float_to_half(0x3p-25f), 0x0002);             // 1.5 steps: to even (2)
  EXPECT_EQ(float_to_half(1.0f + 0x1p-11f), 0x3c00);      // tie between 1 and 1 + 2^-10
  EXPECT_EQ(float_to_half(1.0f + 0x3p-11f), 0x3c02);      // tie: to even
  EXPECT_EQ(float_to_half(0x1p-14f), 0x0400);             // smallest normal
  EXPECT_EQ(float_to_half(0x1p-14f - 0x1p-25f), 0x0400);  // just below rounds up to it
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7c00);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(std::nanf("")))));
}

TEST(Half, EveryHalfRoundTripsExactlyThroughFloat) {
  for (std::uint32_t h = 0; h < 0x10000; ++h) {
    const auto bits = static_cast<std::uint16_t>(h);
    const float f = half_to_float(bits);
    if (std::isnan(f)) continue;
    ASSERT_EQ(float_to_half(f), bits) << std::hex << h;
  }
}

TEST(Half, SafetensorsStoresF16AndReadsItAsFloat) {
  const std::vector<float> v = {0.5f, -1.25f, 3.0e-3f, 1000.0f};
  Safetensors st;
  st.tensors.push_back(Tensor::f16("w", {2, 2}, v));
  const Safetensors back = parse_safetensors(serialize_safetensors(st), "mem");
  EXPECT_EQ(back.at("w").dtype, DType::kF16);
  EXPECT_EQ(back.at("w").bytes.size(), 8u);
  const auto f = back.at("w").as_f32();
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(f[i], v[i], std::abs(v[i]) * 1e-3);
}

}  // namespace
}  // namespace erd::io
