// The reference test of the image ops: a tiny two-scale trunk (conv 5x5/2 -> ReLU -> 2x2 max
// pool -> conv 3x3 -> nearest 2x upsampling) must give PyTorch's output and the gradients of
// its input and weights (fixture written by tools/reference/conv_torch.py from autograd).
#include <cmath>

#include <gtest/gtest.h>

#include "erd/io/safetensors.h"
#include "erd/nn/conv.h"
#include "erd/nn/linear.h"

namespace erd::nn {
namespace {

void expect_close(const std::string& what, const std::vector<float>& ours,
                  const std::vector<float>& ref) {
  ASSERT_EQ(ours.size(), ref.size()) << what;
  for (std::size_t i = 0; i < ref.size(); ++i)
    EXPECT_NEAR(ours[i], ref[i], 2e-5 + 2e-5 * std::abs(ref[i])) << what << "[" << i << "]";
}

TEST(ConvTorchReference, OutputAndAllGradientsMatchPyTorch) {
  const io::Safetensors fx = io::read_safetensors(
      std::string(ERD_SOURCE_DIR) + "/tests/fixtures/conv_torch_reference.safetensors");
  const Index N = 2, C = 3, H = 12, W = 16, O1 = 4, O2 = 5;
  const auto x = fx.at("x").as_f32(), w1 = fx.at("w1").as_f32(), b1 = fx.at("b1").as_f32();
  const auto w2 = fx.at("w2").as_f32(), b2 = fx.at("b2").as_f32(), R = fx.at("R").as_f32();
  const Conv2dShape s1{N, C, H, W, O1, 5, 2, 2};
  const Index H1 = s1.Ho(), W1 = s1.Wo();  // 6 x 8
  const Conv2dShape s2{N, O1, H1 / 2, W1 / 2, O2, 3, 1, 1};
  std::vector<float> col(
      static_cast<std::size_t>(std::max(conv2d_col_size(s1), conv2d_col_size(s2))));
  std::vector<float> a1(static_cast<std::size_t>(N * O1 * H1 * W1));
  conv2d_forward(x.data(), w1.data(), b1.data(), s1, col.data(), a1.data());
  relu_forward(a1.data(), static_cast<Index>(a1.size()), a1.data());
  std::vector<float> p(a1.size() / 4);
  std::vector<std::int32_t> arg(p.size());
  max_pool2_forward(a1.data(), N, O1, H1, W1, p.data(), arg.data());
  std::vector<float> a2(static_cast<std::size_t>(N * O2 * s2.Ho() * s2.Wo()));
  conv2d_forward(p.data(), w2.data(), b2.data(), s2, col.data(), a2.data());
  std::vector<float> y(a2.size() * 4);
  upsample_nearest2x_forward(a2.data(), N, O2, s2.Ho(), s2.Wo(), y.data());
  expect_close("y", y, fx.at("y").as_f32());

  // Backward from dL/dy = R.
  std::vector<float> da2(a2.size()), dp(p.size()), da1(a1.size()), dx(x.size());
  std::vector<float> dw1(w1.size()), db1(b1.size()), dw2(w2.size()), db2(b2.size());
  upsample_nearest2x_backward(R.data(), N, O2, s2.Ho(), s2.Wo(), da2.data());
  conv2d_backward(da2.data(), p.data(), w2.data(), s2, col.data(), dp.data(), dw2.data(),
                  db2.data());
  max_pool2_backward(dp.data(), arg.data(), N, O1, H1, W1, da1.data());
  std::vector<float> dr(da1.size());
  relu_backward(da1.data(), a1.data(), static_cast<Index>(a1.size()), dr.data());
  conv2d_backward(dr.data(), x.data(), w1.data(), s1, col.data(), dx.data(), dw1.data(),
                  db1.data());
  expect_close("grad/x", dx, fx.at("grad/x").as_f32());
  expect_close("grad/w1", dw1, fx.at("grad/w1").as_f32());
  expect_close("grad/b1", db1, fx.at("grad/b1").as_f32());
  expect_close("grad/w2", dw2, fx.at("grad/w2").as_f32());
  expect_close("grad/b2", db2, fx.at("grad/b2").as_f32());
}

}  // namespace
}  // namespace erd::nn
