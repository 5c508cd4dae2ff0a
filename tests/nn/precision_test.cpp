#include "erd/nn/precision.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/nn/conv.h"
#include "erd/nn/gemm.h"
#include "erd/nn/linear.h"
#include "erd/nn/lstm.h"

#include "tests/test_util.h"

namespace erd::nn {
namespace {

// Sets a precision for one test and puts F32 back after it.
class PrecisionScope {
 public:
  explicit PrecisionScope(Precision p) : in_force_(set_precision(p)) {}
  ~PrecisionScope() { set_precision(Precision::kF32); }
  bool bf16() const { return in_force_ == Precision::kBf16; }

 private:
  Precision in_force_;
};

#define SKIP_WITHOUT_BF16(scope) \
  if (!(scope).bf16()) GTEST_SKIP() << "this CPU has no AVX-512 BF16 instructions"

std::vector<float> uniform(std::size_t n, unsigned seed, float a = 1.0f) {
  return erd::testing::random_floats(n, seed, a);
}

std::vector<float> rounded(const std::vector<float>& v) {
  std::vector<float> r(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) r[i] = bf16_to_float(float_to_bf16(v[i]));
  return r;
}

double relative_l2(const std::vector<float>& got, const std::vector<float>& want) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    num += (double(got[i]) - want[i]) * (double(got[i]) - want[i]);
    den += double(want[i]) * want[i];
  }
  return std::sqrt(num / den);
}

TEST(Bf16, RoundsToNearestEvenAndKeepsSpecialValues) {
  EXPECT_EQ(float_to_bf16(1.0f), 0x3f80);
  EXPECT_EQ(float_to_bf16(1.0f + 0x1p-8f), 0x3f80);             // halfway, to the even 1.0
  EXPECT_EQ(float_to_bf16(1.0f + 3 * 0x1p-8f), 0x3f82);         // halfway, to the even 1 + 2^-6
  EXPECT_EQ(float_to_bf16(1.0f + 0x1p-8f + 0x1p-20f), 0x3f81);  // above halfway: up
  EXPECT_EQ(float_to_bf16(-2.0f), 0xc000);
  EXPECT_EQ(float_to_bf16(std::numeric_limits<float>::infinity()), 0x7f80);
  EXPECT_TRUE(std::isnan(bf16_to_float(float_to_bf16(std::numeric_limits<float>::quiet_NaN()))));
  // A NaN whose payload sits in the low half only must not round to infinity.
  EXPECT_TRUE(std::isnan(bf16_to_float(float_to_bf16(std::bit_cast<float>(0x7f800001u)))));
  EXPECT_EQ(bf16_to_float(0x3f81), 1.0f + 0x1p-7f);
}

TEST(Bf16, TheVectorConversionEqualsTheScalarOne) {
  // 37 columns: two vectors of 16 and a tail; a row stride wider than the row.
  const Index rows = 3, cols = 37, ld = 40;
  const std::vector<float> src = uniform(static_cast<std::size_t>(rows * ld), 3, 1e3f);
  std::vector<std::uint16_t> dst(static_cast<std::size_t>(rows * cols));
  to_bf16(src.data(), rows, cols, ld, dst.data(), cols);
  for (Index r = 0; r < rows; ++r) {
    for (Index c = 0; c < cols; ++c) {
      EXPECT_EQ(dst[r * cols + c], float_to_bf16(src[r * ld + c])) << r << "," << c;
    }
  }
}

TEST(Bf16, ParsesItsNamesAndRejectsOthers) {
  EXPECT_EQ(parse_precision("f32"), Precision::kF32);
  EXPECT_EQ(parse_precision("bf16"), Precision::kBf16);
  EXPECT_THROW(parse_precision("fp16"), Error);
}

// Under BF16 a product is exactly the F32 product of the BF16-rounded inputs, up to the order
// of the F32 sums: the inputs are rounded once and nothing is accumulated in BF16 (a BF16
// accumulator would be off by about 2^-9 of the sum, here 1e-3, not 1e-6).
TEST(Bf16, GemmIsTheF32ProductOfTheRoundedInputs) {
  const PrecisionScope scope(Precision::kBf16);
  SKIP_WITHOUT_BF16(scope);
  for (bool scoped : {false, true}) {
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        // M = 1 with B^T is the batch-1 generation step (its own kernel, gemm_bf16.cpp); K = 301
        // leaves a tail of 13 after the vectors of 32 and the packed blocks of 32 rows, N = 93 one
        // after the rows of 4 and 29 after the packed blocks of 64 columns.
        for (const auto& [M, beta] :
             {std::pair<Index, float>{37, 0.0f}, {37, 1.0f}, {37, 0.5f}, {1, 0.0f}, {1, 0.5f}}) {
          const Index N = 93, K = 301, pad = 3;
          const Index lda = (ta ? M : K) + pad, ldb = (tb ? K : N) + pad, ldc = N + pad;
          const auto A = uniform(static_cast<std::size_t>((ta ? K : M) * lda), 1);
          const auto B = uniform(static_cast<std::size_t>((tb ? N : K) * ldb), 2);
          auto C = uniform(static_cast<std::size_t>(M * ldc), 4);
          auto R = C;
          if (beta == 0.0f) std::fill(C.begin(), C.end(), std::nanf(""));  // never read
          {
            // B as a scope's weights: converted once into oneDNN's packed layout (or, for one
            // row, the plain copy), which must give the same products.
            std::optional<Bf16Weights> weights;
            if (scoped) weights.emplace(B);
            gemm<float>(ta, tb, M, N, K, 0.75f, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
          }
          gemm_reference<float>(ta, tb, M, N, K, 0.75f, rounded(A).data(), lda, rounded(B).data(),
                                ldb, beta, R.data(), ldc);
          for (Index i = 0; i < M; ++i) {
            for (Index j = 0; j < N; ++j) {
              ASSERT_NEAR(C[i * ldc + j], R[i * ldc + j], 2e-5)
                  << "scoped " << scoped << " M " << M << " ta " << ta << " tb " << tb << " beta "
                  << beta << " at " << i << "," << j;
            }
          }
        }
      }
    }
  }
}

// The live Bf16Weights is what the products read: a weight converted by a first product is
// read from the scope's copy by the next, so a change in between is not seen until the scope
// ends (the contract: weights must not change while it lives). Both forms are checked, the
// plain copy (one row: the generation kernel) and the packed one (two rows: oneDNN's matmul).
// An operand reaching past a scope's end is not served by it, and scopes nest.
TEST(Bf16, ProductsReadTheLiveWeightCopy) {
  const PrecisionScope scope(Precision::kBf16);
  SKIP_WITHOUT_BF16(scope);
  for (const Index rows : {1, 2}) {
    std::vector<float> w = {1.0f, 2.0f, 3.0f, 4.0f};
    const std::vector<float> x = {1.0f, 1.0f, 1.0f, 1.0f};
    float y[4];
    auto product = [&] {  // y [rows, 2] = x [rows, 2] w^T
      gemm<float>(false, true, rows, 2, 2, 1.0f, x.data(), 2, w.data(), 2, 0.0f, y, 2);
    };
    {
      const Bf16Weights mirror(w);
      product();
      EXPECT_EQ(y[0], 3.0f);
      w[0] = 100.0f;
      product();
      EXPECT_EQ(y[0], 3.0f) << rows << " rows: 1 + 2 from the copy, not 100 + 2";
      {
        const std::vector<float> other = {5.0f, 6.0f};
        const Bf16Weights inner(other);
        product();
        EXPECT_EQ(y[1], 7.0f) << rows << " rows: the outer scope still serves w";
      }
      const Bf16Weights head(std::span<const float>(w.data(), 2));
      product();
      EXPECT_EQ(y[0], 3.0f) << rows << " rows: [w, w + 4) lies in the outer scope only";
    }
    product();
    EXPECT_EQ(y[0], 102.0f) << rows << " rows: no scope, converted afresh";
  }
}

// How far BF16 moves each op from F32, ||bf16 - f32|| / ||f32|| over outputs and gradients,
// on the shapes of the networks (an ERD layer of 500 units, 16 sequences of 50 steps).
//
// The bound: rounding to 8 significant bits leaves a relative error of at most 2^-8 per input,
// about 2^-8 / sqrt(3) = 2.3e-3 RMS when it is spread evenly. A product's term a b carries the
// errors of both, but summed over many terms of random sign the errors partly cancel against
// the sum's own growth, so an output is off by about 2e-3 to 3e-3 of its norm: measured 2.1e-3
// to 2.2e-3 for the linear layer (output, dx, dw) and 0.9e-3 to 3.0e-3 for the LSTM over 50
// steps (h, c, dx and the weight gradients; the cell carries each step's error into the next).
// The bounds, 1e-2 for one product and 1.5e-2 through the recurrence, are about five times what
// was measured; a BF16 accumulator or an operand read with the wrong stride breaks them by far,
// and an op that silently ran in F32 fails the lower check (1e-4).
void expect_close(const std::function<void(std::vector<std::vector<float>>&)>& run, double bound,
                  const char* what) {
  std::vector<std::vector<float>> f32, bf16;
  {
    const PrecisionScope scope(Precision::kF32);
    run(f32);
  }
  const PrecisionScope scope(Precision::kBf16);
  if (!scope.bf16()) GTEST_SKIP() << "this CPU has no AVX-512 BF16 instructions";
  run(bf16);
  ASSERT_EQ(f32.size(), bf16.size());
  for (std::size_t k = 0; k < f32.size(); ++k) {
    const double rel = relative_l2(bf16[k], f32[k]);
    std::printf("%s output %zu: |bf16 - f32| / |f32| = %.2e\n", what, k, rel);
    EXPECT_LT(rel, bound) << what << " output " << k;
    EXPECT_GT(rel, 1e-4) << what << " output " << k << " did not run in BF16";
  }
}

TEST(Bf16, LinearForwardAndBackwardStayWithinTheBound) {
  const Index N = 800, I = 500, O = 500;
  const auto x = uniform(static_cast<std::size_t>(N * I), 1);
  const auto w = uniform(static_cast<std::size_t>(O * I), 2, 0.05f);
  const auto dy = uniform(static_cast<std::size_t>(N * O), 3);
  expect_close(
      [&](std::vector<std::vector<float>>& out) {
        std::vector<float> y(static_cast<std::size_t>(N * O)), dx(x.size()), dw(w.size()),
            db(static_cast<std::size_t>(O));
        const Bf16Weights mirror(w);
        linear_forward<float>(x.data(), w.data(), nullptr, N, I, O, y.data());
        linear_backward<float>(dy.data(), x.data(), w.data(), N, I, O, dx.data(), dw.data(),
                               db.data());
        out = {y, dx, dw};
      },
      1e-2, "linear");
}

TEST(Bf16, LstmForwardAndBackwardStayWithinTheBound) {
  const Index T = 50, B = 16, D = 500, H = 500;
  const auto x = uniform(static_cast<std::size_t>(T * B * D), 1);
  const auto w_ih = uniform(static_cast<std::size_t>(4 * H * D), 2, 0.05f);
  const auto w_hh = uniform(static_cast<std::size_t>(4 * H * H), 3, 0.05f);
  const auto b = uniform(static_cast<std::size_t>(4 * H), 4, 0.1f);
  const auto peep = uniform(static_cast<std::size_t>(3 * H), 5, 0.1f);
  const auto dh = uniform(static_cast<std::size_t>(T * B * H), 6);
  expect_close(
      [&](std::vector<std::vector<float>>& out) {
        const std::size_t n = static_cast<std::size_t>(T * B * H);
        std::vector<float> gates(4 * n), c(n), tanh_c(n), h(n);
        const LstmParams<float> p{w_ih.data(), w_hh.data(), b.data(), peep.data()};
        const LstmCache<float> cache{gates.data(), c.data(), tanh_c.data(), h.data()};
        std::vector<float> scratch(static_cast<std::size_t>(lstm_scratch_size(T, B, H)));
        std::vector<float> gw_ih(w_ih.size()), gw_hh(w_hh.size()), gb(b.size()), gpeep(peep.size()),
            dx(x.size());
        const LstmGrads<float> g{gw_ih.data(), gw_hh.data(), gb.data(), gpeep.data()};
        lstm_forward<float>(x.data(), p, T, B, D, H, nullptr, nullptr, cache);
        lstm_backward<float>(dh.data(), x.data(), p, T, B, D, H, nullptr, nullptr, cache, 0.0f, 0,
                             scratch.data(), g, dx.data());
        out = {h, c, dx, gw_ih, gw_hh, gb};
      },
      1.5e-2, "lstm");
}

// The detector's second convolution (docs/spec/video.md 4.6: 32 -> 64 channels, 5 x 5, on the
// 64 x 64 maps of conv1) for 4 crops: oneDNN's BF16 kernels, F32 accumulation. Each output
// sums 800 terms, so the bound of one product holds (the same rounding argument as above).
TEST(Bf16, ConvolutionForwardAndBackwardStayWithinTheBound) {
  const Conv2dShape s{4, 32, 64, 64, 64, 5, 1, 2};
  const auto x = uniform(static_cast<std::size_t>(s.N * s.C * s.H * s.W), 1);
  const auto w = uniform(static_cast<std::size_t>(s.O * s.C * s.K * s.K), 2, 0.05f);
  const auto b = uniform(static_cast<std::size_t>(s.O), 3, 0.1f);
  const auto dy = uniform(static_cast<std::size_t>(s.N * s.O * s.Ho() * s.Wo()), 4);
  expect_close(
      [&](std::vector<std::vector<float>>& out) {
        std::vector<float> y(dy.size()), dx(x.size()), dw(w.size()), db(b.size());
        conv2d_forward<float>(x.data(), w.data(), b.data(), s, nullptr, y.data());
        conv2d_backward<float>(dy.data(), x.data(), w.data(), s, nullptr, dx.data(), dw.data(),
                               db.data());
        out = {y, dx, dw, db};
      },
      1e-2, "conv2d");
}

}  // namespace
}  // namespace erd::nn
