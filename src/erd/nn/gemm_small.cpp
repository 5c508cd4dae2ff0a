#include "erd/nn/gemm_small.h"

#include <immintrin.h>

#include <algorithm>
#include <utility>

#include "erd/nn/omp_blocks.h"

namespace erd::nn::detail {
namespace {

constexpr Index kMaxSide = 64;     // M and K
constexpr Index kMinWidth = 1024;  // N
constexpr int kRows = 6;           // rows of a register block
constexpr int kVectors = 4;        // 16-column vectors of a register block: 6 x 4 = 24 zmm

bool cpu_has_avx512() {
  static const bool has = __builtin_cpu_supports("avx512f") != 0;
  return has;
}

// Rows [r0, r0 + R) of C over the 64 columns from n0, the vectors past `vectors` skipped and
// the last masked to `tail`, all K terms at once: c(r, n) = alpha sum_k a(r, k) b(k, n) +
// beta c(r, n), with a(r, k) = A[r lda + k] or, transposed, A[k lda + r]. Per k: 4 vectors of
// B (256 contiguous bytes), R broadcasts of A, 4 R multiply-adds. The sum runs k = 0, 1, ...,
// K - 1 for every element whatever the blocking, so results do not depend on it. The 4 R
// accumulators are named variables (macros): held in arrays, GCC 12 stored them to the stack
// at every k and the kernel ran at a third of the speed.
template <int R, bool kTransA>
__attribute__((target("avx512f"))) void block(Index r0, Index n0, int vectors, __mmask16 tail,
                                              Index K, float alpha, const float* A, Index lda,
                                              const float* B, Index ldb, float beta, float* C,
                                              Index ldc) {
  static_assert(R >= 1 && R <= 6);
  const __mmask16 m0 = vectors > 1 ? __mmask16{0xffff} : tail;
  const __mmask16 m1 = vectors > 2 ? __mmask16{0xffff} : vectors == 2 ? tail : __mmask16{0};
  const __mmask16 m2 = vectors > 3 ? __mmask16{0xffff} : vectors == 3 ? tail : __mmask16{0};
  const __mmask16 m3 = vectors == 4 ? tail : __mmask16{0};
#define ERD_ROW_DECL(r) \
  __m512 c##r##0 = _mm512_setzero_ps(), c##r##1 = c##r##0, c##r##2 = c##r##0, c##r##3 = c##r##0
  ERD_ROW_DECL(0);
  ERD_ROW_DECL(1);
  ERD_ROW_DECL(2);
  ERD_ROW_DECL(3);
  ERD_ROW_DECL(4);
  ERD_ROW_DECL(5);
#undef ERD_ROW_DECL
  for (Index k = 0; k < K; ++k) {
    const float* b_row = B + k * ldb + n0;
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, b_row);
    const __m512 b1 = _mm512_maskz_loadu_ps(m1, b_row + 16);
    const __m512 b2 = _mm512_maskz_loadu_ps(m2, b_row + 32);
    const __m512 b3 = _mm512_maskz_loadu_ps(m3, b_row + 48);
#define ERD_ROW_FMA(r)                                                                      \
  if constexpr (r < R) {                                                                    \
    const __m512 a = _mm512_set1_ps(kTransA ? A[k * lda + r0 + r] : A[(r0 + r) * lda + k]); \
    c##r##0 = _mm512_fmadd_ps(a, b0, c##r##0);                                              \
    c##r##1 = _mm512_fmadd_ps(a, b1, c##r##1);                                              \
    c##r##2 = _mm512_fmadd_ps(a, b2, c##r##2);                                              \
    c##r##3 = _mm512_fmadd_ps(a, b3, c##r##3);                                              \
  }
    ERD_ROW_FMA(0);
    ERD_ROW_FMA(1);
    ERD_ROW_FMA(2);
    ERD_ROW_FMA(3);
    ERD_ROW_FMA(4);
    ERD_ROW_FMA(5);
#undef ERD_ROW_FMA
  }
  const __m512 va = _mm512_set1_ps(alpha);
  const __m512 vb = _mm512_set1_ps(beta);
  const bool accumulate = beta != 0.0f;
#define ERD_OUT(c, m, acc)                                                   \
  {                                                                          \
    __m512 v = _mm512_mul_ps(va, acc);                                       \
    if (accumulate) v = _mm512_fmadd_ps(vb, _mm512_maskz_loadu_ps(m, c), v); \
    _mm512_mask_storeu_ps(c, m, v);                                          \
  }
#define ERD_ROW_OUT(r)                  \
  if constexpr (r < R) {                \
    float* c = C + (r0 + r) * ldc + n0; \
    ERD_OUT(c, m0, c##r##0)             \
    ERD_OUT(c + 16, m1, c##r##1)        \
    ERD_OUT(c + 32, m2, c##r##2)        \
    ERD_OUT(c + 48, m3, c##r##3)        \
  }
  ERD_ROW_OUT(0);
  ERD_ROW_OUT(1);
  ERD_ROW_OUT(2);
  ERD_ROW_OUT(3);
  ERD_ROW_OUT(4);
  ERD_ROW_OUT(5);
#undef ERD_ROW_OUT
#undef ERD_OUT
}

template <bool kTransA>
using BlockFn = void (*)(Index, Index, int, __mmask16, Index, float, const float*, Index,
                         const float*, Index, float, float*, Index);

// The instantiation for a block of `rows` rows (1 to kRows).
template <bool kTransA, int... Rs>
constexpr BlockFn<kTransA> pick(int rows, std::integer_sequence<int, Rs...>) {
  BlockFn<kTransA> fn = nullptr;
  ((rows == Rs + 1 ? (fn = &block<Rs + 1, kTransA>, 0) : 0), ...);
  return fn;
}

template <bool kTransA>
void run(Index M, Index N, Index K, float alpha, const float* A, Index lda, const float* B,
         Index ldb, float beta, float* C, Index ldc) {
  constexpr Index kWidth = 16 * kVectors;
  const Index panels = (N + kWidth - 1) / kWidth;
  // Column panels over the threads: each element of C is one panel's, so the result does not
  // depend on the thread count. Within a panel, B's 64 columns (K x 256 bytes) stay in L1
  // while every block of rows passes over them.
  omp_blocks(panels, 4, [&](Index begin, Index end) {
    for (Index j = begin; j < end; ++j) {
      const Index n0 = j * kWidth;
      const Index width = std::min<Index>(kWidth, N - n0);
      const int vectors = static_cast<int>((width + 15) / 16);
      const Index last = width - 16 * (vectors - 1);
      const auto tail = static_cast<__mmask16>(last == 16 ? 0xffff : (1u << last) - 1);
      for (Index r0 = 0; r0 < M; r0 += kRows) {
        const int rows = static_cast<int>(std::min<Index>(kRows, M - r0));
        pick<kTransA>(rows, std::make_integer_sequence<int, kRows>{})(
            r0, n0, vectors, tail, K, alpha, A, lda, B, ldb, beta, C, ldc);
      }
    }
  });
}

// C = alpha A B^T + beta C for A [M, K] and B [N, K] with M, N small and K long (the temporal
// layers' weight gradients, a sum over batch x dims): rows [i0, i0 + I) of A against rows
// [j0, j0 + J) of B, each of the I x J sums in the 16 lanes of one register over k, then
// reduced. The lanes take k = 16 q + l in order of q and are added in order of l, whatever the
// blocking and the thread count.
template <int I, int J>
__attribute__((target("avx512f"))) void dot_block(Index i0, Index j0, Index K, float alpha,
                                                  const float* A, Index lda, const float* B,
                                                  Index ldb, float beta, float* C, Index ldc) {
  static_assert(I >= 1 && I <= 4 && J >= 1 && J <= 6);
  __m512 acc[4][6];
#define ERD_ZERO(i, j) \
  if constexpr (i < I && j < J) acc[i][j] = _mm512_setzero_ps();
#define ERD_ZERO_ROW(i) \
  ERD_ZERO(i, 0) ERD_ZERO(i, 1) ERD_ZERO(i, 2) ERD_ZERO(i, 3) ERD_ZERO(i, 4) ERD_ZERO(i, 5)
  ERD_ZERO_ROW(0);
  ERD_ZERO_ROW(1);
  ERD_ZERO_ROW(2);
  ERD_ZERO_ROW(3);
#undef ERD_ZERO_ROW
#undef ERD_ZERO
  const Index full = K / 16 * 16;
  const auto tail = static_cast<__mmask16>(K == full ? 0 : (1u << (K - full)) - 1);
  for (Index k = 0; k < K; k += 16) {
    const __mmask16 m = k < full ? __mmask16{0xffff} : tail;
    __m512 a[4], b[6];
#define ERD_LOAD_A(i) \
  if constexpr (i < I) a[i] = _mm512_maskz_loadu_ps(m, A + (i0 + i) * lda + k);
#define ERD_LOAD_B(j) \
  if constexpr (j < J) b[j] = _mm512_maskz_loadu_ps(m, B + (j0 + j) * ldb + k);
    ERD_LOAD_A(0);
    ERD_LOAD_A(1);
    ERD_LOAD_A(2);
    ERD_LOAD_A(3);
    ERD_LOAD_B(0);
    ERD_LOAD_B(1);
    ERD_LOAD_B(2);
    ERD_LOAD_B(3);
    ERD_LOAD_B(4);
    ERD_LOAD_B(5);
#undef ERD_LOAD_A
#undef ERD_LOAD_B
#define ERD_FMA(i, j) \
  if constexpr (i < I && j < J) acc[i][j] = _mm512_fmadd_ps(a[i], b[j], acc[i][j]);
#define ERD_FMA_ROW(i) \
  ERD_FMA(i, 0) ERD_FMA(i, 1) ERD_FMA(i, 2) ERD_FMA(i, 3) ERD_FMA(i, 4) ERD_FMA(i, 5)
    ERD_FMA_ROW(0);
    ERD_FMA_ROW(1);
    ERD_FMA_ROW(2);
    ERD_FMA_ROW(3);
#undef ERD_FMA_ROW
#undef ERD_FMA
  }
  alignas(64) float lanes[16];
  for (int i = 0; i < I; ++i) {
    for (int j = 0; j < J; ++j) {
      _mm512_store_ps(lanes, acc[i][j]);
      float sum = 0.0f;
      for (int l = 0; l < 16; ++l) sum += lanes[l];
      float& c = C[(i0 + i) * ldc + j0 + j];
      c = beta == 0.0f ? alpha * sum : alpha * sum + beta * c;
    }
  }
}

using DotFn = void (*)(Index, Index, Index, float, const float*, Index, const float*, Index, float,
                       float*, Index);

template <int I, int... Js>
constexpr DotFn pick_dot_j(int j, std::integer_sequence<int, Js...>) {
  DotFn fn = nullptr;
  ((j == Js + 1 ? (fn = &dot_block<I, Js + 1>, 0) : 0), ...);
  return fn;
}

DotFn pick_dot(int i, int j) {
  const auto js = std::make_integer_sequence<int, 6>{};
  switch (i) {
    case 1:
      return pick_dot_j<1>(j, js);
    case 2:
      return pick_dot_j<2>(j, js);
    case 3:
      return pick_dot_j<3>(j, js);
    default:
      return pick_dot_j<4>(j, js);
  }
}

void run_dot(Index M, Index N, Index K, float alpha, const float* A, Index lda, const float* B,
             Index ldb, float beta, float* C, Index ldc) {
  const Index row_blocks = (M + 3) / 4, col_blocks = (N + 5) / 6;
  // Output blocks over the threads; each sum is one block's (see dot_block).
  omp_blocks(row_blocks * col_blocks, 4, [&](Index begin, Index end) {
    for (Index b = begin; b < end; ++b) {
      const Index i0 = b / col_blocks * 4, j0 = b % col_blocks * 6;
      const int rows = static_cast<int>(std::min<Index>(4, M - i0));
      const int cols = static_cast<int>(std::min<Index>(6, N - j0));
      pick_dot(rows, cols)(i0, j0, K, alpha, A, lda, B, ldb, beta, C, ldc);
    }
  });
}

}  // namespace

bool gemm_small_applies(bool trans_a, bool trans_b, Index M, Index N, Index K) {
  if (!cpu_has_avx512()) return false;
  if (!trans_b) return M <= kMaxSide && K <= kMaxSide && K > 0 && N >= kMinWidth;
  return !trans_a && M <= kMaxSide && N <= kMaxSide && K >= kMinWidth;  // A B^T, a long sum
}

void gemm_small(bool trans_a, bool trans_b, Index M, Index N, Index K, float alpha, const float* A,
                Index lda, const float* B, Index ldb, float beta, float* C, Index ldc) {
  if (trans_b) {
    run_dot(M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
  } else if (trans_a) {
    run<true>(M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
  } else {
    run<false>(M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
  }
}

}  // namespace erd::nn::detail
