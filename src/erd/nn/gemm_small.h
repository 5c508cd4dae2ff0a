// File: nn/gemm_small.h
//
// gemm<float>'s path for a small left matrix times a wide right one, op(A) [M, K] with M and K
// at most 64 against B [K, N] with N in the thousands: the all-MLP's temporal layers (a 50 x 50
// weight across 50 x 12,288 activations, forward and, with A transposed, backward). oneDNN's
// SGEMM ran these at 85 GFLOP/s on one thread, 38 % of its peak, because with K = 50 it cannot
// amortise its packing; this kernel keeps a column block of C for up to 25 rows in registers,
// each value of B loaded once for 25 multiply-adds (with A's value broadcast from memory).
// Call gemm, not this.
#pragma once

#include "erd/core/types.h"

namespace erd::nn::detail {

// Whether gemm_small serves this product on this CPU (AVX-512, F32 products): op(A) [M, K]
// times B [K, N] with M, K <= 64 and N >= 1024, or A [M, K] times B^T with M, N <= 64 and
// K >= 1024 (the temporal layers' weight gradients, a sum over 12,288 values).
bool gemm_small_applies(bool trans_a, bool trans_b, Index M, Index N, Index K);

// gemm's contract, for the products gemm_small_applies accepts.
void gemm_small(bool trans_a, bool trans_b, Index M, Index N, Index K, float alpha, const float* A,
                Index lda, const float* B, Index ldb, float beta, float* C, Index ldc);

}  // namespace erd::nn::detail
