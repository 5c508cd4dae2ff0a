#include "erd/nn/gemm.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace erd::nn {
namespace {

TEST(Gemm, MatchesTheReferenceForEveryTransposeAndOddShapes) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> u(-1, 1);
  for (bool ta : {false, true}) {
    for (bool tb : {false, true}) {
      const Index M = 7, N = 5, K = 13;
      std::vector<float> A(M * K), B(K * N), C(M * N), R(M * N);
      for (auto& v : A) v = u(gen);
      for (auto& v : B) v = u(gen);
      for (std::size_t k = 0; k < C.size(); ++k) C[k] = R[k] = u(gen);
      const Index lda = ta ? M : K, ldb = tb ? K : N;
      gemm<float>(ta, tb, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, 2.0f, C.data(), N);
      gemm_reference<float>(ta, tb, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, 2.0f, R.data(), N);
      for (std::size_t k = 0; k < C.size(); ++k) EXPECT_NEAR(C[k], R[k], 1e-5) << ta << tb << k;
    }
  }
}

TEST(Gemm, BetaZeroIgnoresWhatCHeld) {
  std::vector<double> A = {1, 2}, B = {3, 4}, C = {std::nan("")};
  gemm<double>(false, false, 1, 1, 2, 1.0, A.data(), 2, B.data(), 1, 0.0, C.data(), 1);
  EXPECT_EQ(C[0], 11.0);
}

TEST(Gemm, SingleRowProductsTakeTheVectorPathAndAgree) {
  std::mt19937 gen(8);
  std::uniform_real_distribution<float> u(-1, 1);
  for (bool ta : {false, true}) {
    for (bool tb : {false, true}) {
      const Index M = 1, N = 33, K = 17;
      const Index lda = ta ? 3 : K;  // a strided column when A is transposed
      std::vector<float> A(K * 3), B(K * N), C(N), R(N);
      for (auto& v : A) v = u(gen);
      for (auto& v : B) v = u(gen);
      for (Index k = 0; k < N; ++k) C[k] = R[k] = u(gen);
      const Index ldb = tb ? K : N;
      gemm<float>(ta, tb, M, N, K, 1.5f, A.data(), lda, B.data(), ldb, 0.5f, C.data(), N);
      gemm_reference<float>(ta, tb, M, N, K, 1.5f, A.data(), lda, B.data(), ldb, 0.5f, R.data(), N);
      for (Index k = 0; k < N; ++k) EXPECT_NEAR(C[k], R[k], 1e-5) << ta << tb << k;
    }
  }
}

// Few rows times a wide B^T goes through the transposed product (gemm.cpp); padded strides
// check that it reads A and B and writes C by their leading dimensions, beta 0 that it does
// not read what C held.
TEST(Gemm, FewRowsTimesAWideTransposedBAgreeWithStrides) {
  std::mt19937 gen(9);
  std::uniform_real_distribution<float> u(-1, 1);
  const Index M = 20, N = 2051, K = 9, lda = K + 3, ldb = K + 1, ldc = N + 5;
  std::vector<float> A(M * lda), B(N * ldb);
  for (auto& v : A) v = u(gen);
  for (auto& v : B) v = u(gen);
  for (float beta : {0.0f, 0.5f}) {
    std::vector<float> C(M * ldc), R(M * ldc);
    for (std::size_t k = 0; k < C.size(); ++k) C[k] = R[k] = u(gen);
    if (beta == 0.0f) {
      for (Index i = 0; i < M; ++i) std::fill_n(C.begin() + i * ldc, N, std::nanf(""));
    }
    gemm<float>(false, true, M, N, K, 1.5f, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
    gemm_reference<float>(false, true, M, N, K, 1.5f, A.data(), lda, B.data(), ldb, beta, R.data(),
                          ldc);
    for (std::size_t k = 0; k < C.size(); ++k) ASSERT_NEAR(C[k], R[k], 1e-5) << beta << " " << k;
  }
}

TEST(Gemm, FloatBetaZeroIgnoresWhatCHeldAndAnEmptySumScalesC) {
  std::vector<float> A = {1, 2, 3, 4}, B = {3, 4, 5, 6}, C(4, std::nanf(""));
  gemm<float>(false, false, 2, 2, 2, 1.0f, A.data(), 2, B.data(), 2, 0.0f, C.data(), 2);
  EXPECT_EQ(C, (std::vector<float>{13, 16, 29, 36}));
  gemm<float>(false, false, 2, 2, 0, 1.0f, A.data(), 2, B.data(), 2, 0.5f, C.data(), 2);
  EXPECT_EQ(C, (std::vector<float>{6.5f, 8, 14.5f, 18}));
}

// The same products on OpenBLAS's sgemm (ERD_SGEMM is read once per process, so in a child).
TEST(Gemm, TheOpenBlasBackendAgreesAndAnUnknownOneIsRefused) {
  const auto child = [](const char* backend) {
    std::string command =
        std::string("ERD_SGEMM=") + backend + " " + ::testing::internal::GetArgvs()[0] +
        " --gtest_filter='Gemm.*Agree*:Gemm.Float*' --gtest_brief=1 > /dev/null 2>&1";
    return std::system(command.c_str());
  };
  if (std::getenv("ERD_SGEMM") != nullptr) GTEST_SKIP() << "already the child";
  EXPECT_EQ(child("openblas"), 0);
  EXPECT_NE(child("mkl"), 0);
}

struct ThreadShape {
  bool ta, tb;
  Index M, N, K;
};

// `--threads` must not change results (docs/cli.md): each product bit for bit on one and two
// threads, C = A B + C from a non-zero C.
template <typename T>
void expect_thread_independent(std::initializer_list<ThreadShape> shapes, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<T> u(-1, 1);
  for (const ThreadShape s : shapes) {
    std::vector<T> A(s.M * s.K), B(s.K * s.N), C1(s.M * s.N, T(0.25)), C2(C1);
    for (auto& v : A) v = u(gen);
    for (auto& v : B) v = u(gen);
    const Index lda = s.ta ? s.M : s.K, ldb = s.tb ? s.K : s.N;
    set_gemm_threads(1);
    gemm<T>(s.ta, s.tb, s.M, s.N, s.K, T(1), A.data(), lda, B.data(), ldb, T(1), C1.data(), s.N);
    set_gemm_threads(2);
    gemm<T>(s.ta, s.tb, s.M, s.N, s.K, T(1), A.data(), lda, B.data(), ldb, T(1), C2.data(), s.N);
    EXPECT_EQ(C1, C2) << s.M << " x " << s.N << " x " << s.K;
  }
  set_gemm_threads(1);
}

// A small left matrix times a wide right one (the all-MLP's temporal layers, nn/gemm_small.h):
// 50 rows are a block of 25 twice, 30 a block of 25 and one of 5; N = 12,291 ends in a partial
// column block of 3; A plain and transposed, with padded strides; beta 0 never reads C.
TEST(Gemm, SmallLeftTimesWideRightMatchesTheReference) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const Index M : {50, 30}) {
    for (bool ta : {false, true}) {
      for (float beta : {0.0f, 1.0f, 0.5f}) {
        const Index N = 12291, K = 50, pad = 2;
        const Index lda = (ta ? M : K) + pad, ldb = N + pad, ldc = N + pad;
        std::vector<float> A((ta ? K : M) * lda), B(K * ldb), C(M * ldc), R(M * ldc);
        for (auto& v : A) v = u(gen);
        for (auto& v : B) v = u(gen);
        for (std::size_t k = 0; k < C.size(); ++k) R[k] = C[k] = u(gen);
        if (beta == 0.0f) std::fill(C.begin(), C.end(), std::nanf(""));
        gemm<float>(ta, false, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
        gemm_reference<float>(ta, false, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, beta,
                              R.data(), ldc);
        for (Index i = 0; i < M; ++i) {
          for (Index j = 0; j < N; ++j) {
            ASSERT_NEAR(C[i * ldc + j], R[i * ldc + j], 1e-5)
                << "M " << M << " ta " << ta << " beta " << beta << " at " << i << "," << j;
          }
        }
      }
    }
  }
}

// Their weight gradients, A B^T with a long sum (nn/gemm_small.h): 50 x 50 is blocks of 4 x 6
// with partial blocks on both sides; K = 12,291 ends in a partial vector of 3.
TEST(Gemm, SmallTimesSmallTransposedWithALongSumMatchesTheReference) {
  std::mt19937 gen(12);
  std::uniform_real_distribution<float> u(-1, 1);
  for (float beta : {0.0f, 1.0f, 0.5f}) {
    const Index M = 50, N = 47, K = 12291, pad = 5;
    const Index lda = K + pad, ldb = K + pad, ldc = N + pad;
    std::vector<float> A(M * lda), B(N * ldb), C(M * ldc), R(M * ldc);
    for (auto& v : A) v = u(gen);
    for (auto& v : B) v = u(gen);
    for (std::size_t k = 0; k < C.size(); ++k) R[k] = C[k] = u(gen);
    if (beta == 0.0f) std::fill(C.begin(), C.end(), std::nanf(""));
    gemm<float>(false, true, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, beta, C.data(), ldc);
    gemm_reference<float>(false, true, M, N, K, 0.5f, A.data(), lda, B.data(), ldb, beta, R.data(),
                          ldc);
    for (Index i = 0; i < M; ++i) {
      for (Index j = 0; j < N; ++j) {
        // Sums of 12,291 products of magnitude up to 1: float's rounding reaches about 1e-4.
        ASSERT_NEAR(C[i * ldc + j], R[i * ldc + j], 1e-3)
            << "beta " << beta << " at " << i << "," << j;
      }
    }
  }
}

// The weight-gradient shape of a decoder (a long sum over batch x time) and a recurrent step.
TEST(Gemm, ResultsDoNotDependOnTheThreadCount) {
  expect_thread_independent<float>({{true, false, 54, 100, 4800},
                                    {false, true, 32, 4000, 200},
                                    {false, false, 300, 200, 100},
                                    {false, false, 50, 12288, 50},
                                    {true, false, 50, 12288, 50},
                                    {false, true, 50, 50, 12288}},
                                   10);
}

// The same for double (the GPDM's kernels, K^-1 products and prefix rows), which OpenBLAS
// would compute differently on two threads if gemm let it (nn/blas_threads.h).
TEST(Gemm, DoubleResultsDoNotDependOnTheThreadCount) {
  expect_thread_independent<double>({{false, true, 1200, 1200, 6},
                                     {false, false, 50, 54, 1200},
                                     {true, false, 1200, 3, 1200},
                                     {false, false, 1, 1200, 1200}},
                                    11);
}

}  // namespace
}  // namespace erd::nn
