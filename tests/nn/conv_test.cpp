#include "erd/nn/conv.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/nn/gradcheck.h"

namespace erd::nn {
namespace {

using erd::testing::dot;
using erd::testing::expect_gradient;
using erd::testing::random_vector;

// The definition, loop by loop: y[n,o,i,j] = b[o] + sum_{c,ki,kj} w[o,c,ki,kj]
// x[n,c,i*s-p+ki,j*s-p+kj].
std::vector<double> conv_direct(const std::vector<double>& x, const std::vector<double>& w,
                                const std::vector<double>& b, const Conv2dShape& s) {
  std::vector<double> y(static_cast<std::size_t>(s.N * s.O * s.Ho() * s.Wo()));
  for (Index n = 0; n < s.N; ++n)
    for (Index o = 0; o < s.O; ++o)
      for (Index i = 0; i < s.Ho(); ++i)
        for (Index j = 0; j < s.Wo(); ++j) {
          double v = b[o];
          for (Index c = 0; c < s.C; ++c)
            for (Index ki = 0; ki < s.K; ++ki)
              for (Index kj = 0; kj < s.K; ++kj) {
                const Index yy = i * s.stride - s.pad + ki, xx = j * s.stride - s.pad + kj;
                if (yy < 0 || yy >= s.H || xx < 0 || xx >= s.W) continue;
                v += w[((o * s.C + c) * s.K + ki) * s.K + kj] *
                     x[((n * s.C + c) * s.H + yy) * s.W + xx];
              }
          y[((n * s.O + o) * s.Ho() + i) * s.Wo() + j] = v;
        }
  return y;
}

// Odd shapes: non-square images, strides 1 and 2, padding 0 to 2, kernels 1 to 5.
const Conv2dShape kShapes[] = {{2, 3, 7, 6, 4, 3, 1, 1},
                               {1, 2, 9, 8, 3, 5, 2, 2},
                               {3, 1, 5, 5, 2, 1, 1, 0},
                               {1, 4, 6, 7, 5, 3, 2, 0},
                               {19, 2, 4, 5, 3, 3, 1, 1}};  // more images than one GEMM chunk (16)

TEST(Conv2d, MatchesTheDirectSumOnOddShapes) {
  std::mt19937 gen(1);
  for (const Conv2dShape& s : kShapes) {
    const auto x = random_vector(s.N * s.C * s.H * s.W, gen);
    const auto w = random_vector(s.O * s.C * s.K * s.K, gen), b = random_vector(s.O, gen);
    std::vector<double> col(static_cast<std::size_t>(conv2d_col_size(s)));
    std::vector<double> y(static_cast<std::size_t>(s.N * s.O * s.Ho() * s.Wo()));
    conv2d_forward(x.data(), w.data(), b.data(), s, col.data(), y.data());
    const auto ref = conv_direct(x, w, b, s);
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], ref[i], 1e-12) << i;
  }
}

TEST(Conv2d, GradientsMatchFiniteDifferences) {
  for (unsigned seed : {1u, 2u}) {
    std::mt19937 gen(seed);
    for (const Conv2dShape& s : kShapes) {
      auto x = random_vector(s.N * s.C * s.H * s.W, gen);
      auto w = random_vector(s.O * s.C * s.K * s.K, gen), b = random_vector(s.O, gen);
      const auto R = random_vector(s.N * s.O * s.Ho() * s.Wo(), gen);
      std::vector<double> col(static_cast<std::size_t>(conv2d_col_size(s)));
      auto loss = [&] {
        std::vector<double> y(R.size());
        conv2d_forward(x.data(), w.data(), b.data(), s, col.data(), y.data());
        return dot(y, R);
      };
      std::vector<double> dx(x.size()), dw(w.size()), db(b.size());
      conv2d_backward(R.data(), x.data(), w.data(), s, col.data(), dx.data(), dw.data(), db.data());
      expect_gradient("dx", x, dx, loss);
      expect_gradient("dw", w, dw, loss);
      expect_gradient("db", b, db, loss);
    }
  }
}

std::vector<float> to_float(const std::vector<double>& v) { return {v.begin(), v.end()}; }

void expect_near_float(const char* what, const std::vector<float>& got,
                       const std::vector<double>& ref) {
  ASSERT_EQ(got.size(), ref.size()) << what;
  for (std::size_t i = 0; i < ref.size(); ++i)
    ASSERT_NEAR(got[i], ref[i], 1e-4 + 1e-4 * std::abs(ref[i])) << what << "[" << i << "]";
}

// Float runs on oneDNN, double on im2col (the path checked above): on the odd shapes and the
// detector's own layers, forward and all three gradients agree, backward adds to what the
// gradient buffers held, a gradient not asked for (nullptr) leaves the others right, and a
// second call on the same shape (the cached primitives) gives the same result.
TEST(Conv2d, FloatOnOneDnnMatchesTheDoublePath) {
  std::vector<Conv2dShape> shapes(std::begin(kShapes), std::end(kShapes));
  shapes.push_back({3, 3, 32, 32, 32, 5, 2, 2});   // conv1 of the detector, smaller crop
  shapes.push_back({2, 32, 16, 16, 64, 5, 1, 2});  // conv2
  shapes.push_back({17, 64, 8, 8, 96, 3, 1, 1});   // conv3, an odd batch
  shapes.push_back({2, 64, 16, 16, 14, 5, 1, 0});  // the fine conv6 ('valid')
  std::mt19937 gen(7);
  for (const Conv2dShape& s : shapes) {
    SCOPED_TRACE(::testing::Message() << "N " << s.N << " C " << s.C << " H " << s.H << " W " << s.W
                                      << " O " << s.O << " K " << s.K);
    const auto x = random_vector(s.N * s.C * s.H * s.W, gen);
    const auto w = random_vector(s.O * s.C * s.K * s.K, gen), b = random_vector(s.O, gen);
    const auto dy = random_vector(s.N * s.O * s.Ho() * s.Wo(), gen);
    const auto dx0 = random_vector(x.size(), gen), dw0 = random_vector(w.size(), gen);
    const auto db0 = random_vector(b.size(), gen);
    std::vector<double> col(static_cast<std::size_t>(conv2d_col_size(s))), y(dy.size());
    conv2d_forward(x.data(), w.data(), b.data(), s, col.data(), y.data());
    auto dx = dx0, dw = dw0, db = db0;
    conv2d_backward(dy.data(), x.data(), w.data(), s, col.data(), dx.data(), dw.data(), db.data());

    const auto xf = to_float(x), wf = to_float(w), bf = to_float(b), dyf = to_float(dy);
    std::vector<float> colf(col.size()), yf(y.size());
    for (int pass = 0; pass < 2; ++pass) {
      conv2d_forward(xf.data(), wf.data(), bf.data(), s, colf.data(), yf.data());
      expect_near_float("y", yf, y);
      auto dxf = to_float(dx0), dwf = to_float(dw0), dbf = to_float(db0);
      conv2d_backward(dyf.data(), xf.data(), wf.data(), s, colf.data(), dxf.data(), dwf.data(),
                      dbf.data());
      expect_near_float("dx", dxf, dx);
      expect_near_float("dw", dwf, dw);
      expect_near_float("db", dbf, db);
    }
    // One gradient at a time, the others skipped.
    auto dxf = to_float(dx0);
    conv2d_backward(dyf.data(), xf.data(), wf.data(), s, colf.data(), dxf.data(),
                    static_cast<float*>(nullptr), static_cast<float*>(nullptr));
    expect_near_float("dx alone", dxf, dx);
    auto dbf = to_float(db0);
    conv2d_backward(dyf.data(), xf.data(), wf.data(), s, colf.data(), static_cast<float*>(nullptr),
                    static_cast<float*>(nullptr), dbf.data());
    expect_near_float("db alone", dbf, db);
    // No bias: the output without b.
    conv2d_forward(xf.data(), wf.data(), static_cast<const float*>(nullptr), s, colf.data(),
                   yf.data());
    std::vector<double> y_nobias(y);
    for (Index i = 0; i < static_cast<Index>(y.size()); ++i)
      y_nobias[i] -= b[(i / (s.Ho() * s.Wo())) % s.O];
    expect_near_float("y without bias", yf, y_nobias);
  }
}

TEST(Conv2d, RejectsAKernelLargerThanThePaddedImage) {
  EXPECT_THROW(conv2d_col_size({1, 1, 2, 2, 1, 5, 1, 1}), Error);
  EXPECT_EQ((Conv2dShape{1, 3, 128, 128, 32, 5, 2, 2}.Ho()), 64);  // conv1, docs/spec/video.md 4.6
  EXPECT_EQ((Conv2dShape{1, 64, 16, 16, 14, 5, 1, 0}.Ho()), 12);   // the fine conv6
}

TEST(MaxPool2, PicksTheFirstMaximumAndRoutesTheGradientThere) {
  const std::vector<double> x = {1,  3,  2, 0,  //
                                 3,  0,  5, 5,  //
                                 -1, -2, 0, 0,  //
                                 -3, -4, 0, 1};
  std::vector<double> y(4);
  std::vector<std::int32_t> arg(4);
  max_pool2_forward(x.data(), 1, 1, 4, 4, y.data(), arg.data());
  EXPECT_EQ(y, (std::vector<double>{3, 5, -1, 1}));
  EXPECT_EQ(arg, (std::vector<std::int32_t>{1, 6, 8, 15}));  // ties: the first in row order
  std::mt19937 gen(3);
  auto xr = random_vector(2 * 3 * 6 * 4, gen);
  const auto R = random_vector(2 * 3 * 3 * 2, gen);
  auto loss = [&] {
    std::vector<double> yy(R.size());
    std::vector<std::int32_t> a(R.size());
    max_pool2_forward(xr.data(), 2, 3, 6, 4, yy.data(), a.data());
    return dot(yy, R);
  };
  std::vector<double> yy(R.size()), dx(xr.size());
  std::vector<std::int32_t> a(R.size());
  max_pool2_forward(xr.data(), 2, 3, 6, 4, yy.data(), a.data());
  max_pool2_backward(R.data(), a.data(), 2, 3, 6, 4, dx.data());
  expect_gradient("dx", xr, dx, loss);  // random values: no ties within eps
}

// The float pool runs four windows at a time (SSE2) with a scalar tail: on values from
// {0, 1, 2} (ties everywhere, as after a ReLU) and widths of 1 to 11 windows it must pick the
// same first maxima as the double (scalar) one.
TEST(MaxPool2, FloatPicksTheSameFirstMaximaOnTies) {
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> level(0, 2);
  for (Index Wo = 1; Wo <= 11; ++Wo) {
    const Index N = 2, C = 3, H = 6, W = 2 * Wo;
    std::vector<double> x(static_cast<std::size_t>(N * C * H * W));
    for (auto& v : x) v = level(gen);
    const std::vector<float> xf(x.begin(), x.end());
    std::vector<double> y(x.size() / 4);
    std::vector<float> yf(y.size());
    std::vector<std::int32_t> arg(y.size()), argf(y.size());
    max_pool2_forward(x.data(), N, C, H, W, y.data(), arg.data());
    max_pool2_forward(xf.data(), N, C, H, W, yf.data(), argf.data());
    EXPECT_EQ(argf, arg) << "Wo " << Wo;
    for (std::size_t i = 0; i < y.size(); ++i) EXPECT_EQ(yf[i], y[i]) << i;
  }
  const std::vector<float> x = {1, 3, 2, 0, 3, 0, 5, 5, -1, -2, 0, 0, -3, -4, 0, 1};
  std::vector<float> y(4);
  std::vector<std::int32_t> arg(4);
  max_pool2_forward(x.data(), 1, 1, 4, 4, y.data(), arg.data());
  EXPECT_EQ(arg, (std::vector<std::int32_t>{1, 6, 8, 15}));
}

TEST(Upsample, RepeatsIntoBlocksAndSumsTheBlocksBack) {
  const std::vector<double> x = {1, 2, 3, 4, 5, 6};  // [1, 1, 2, 3]
  std::vector<double> y(24);
  upsample_nearest2x_forward(x.data(), 1, 1, 2, 3, y.data());
  EXPECT_EQ(y[0], 1);
  EXPECT_EQ(y[1], 1);
  EXPECT_EQ(y[6], 1);
  EXPECT_EQ(y[23], 6);
  std::mt19937 gen(5);
  auto xr = random_vector(2 * 2 * 3 * 2, gen);
  const auto R = random_vector(2 * 2 * 6 * 4, gen);
  auto loss = [&] {
    std::vector<double> yy(R.size());
    upsample_nearest2x_forward(xr.data(), 2, 2, 3, 2, yy.data());
    return dot(yy, R);
  };
  std::vector<double> dx(xr.size());
  upsample_nearest2x_backward(R.data(), 2, 2, 3, 2, dx.data());
  expect_gradient("dx", xr, dx, loss);
}

}  // namespace
}  // namespace erd::nn
