// File: nn/gemm.h
//
// The one door to BLAS: C = alpha * op(A) * op(B) + beta * C on row-major matrices, for
// float (training) and double (gradient checks). Every matrix product of the network
// core goes through here, so the BLAS path stays visible and measurable
// (tests compare it with gemm_reference, a naive triple loop; bench_gemm times it against
// OpenBLAS on the shapes the networks run). Float runs on oneDNN's sgemm (twice OpenBLAS's
// speed on Zen 5), single rows on OpenBLAS's sgemv, double on OpenBLAS's dgemm; the
// environment variable ERD_SGEMM=openblas puts float on OpenBLAS's sgemm too. Under
// Precision::kBf16 (nn/precision.h) float products take BF16 inputs on oneDNN's matmul.
//
//   // y[N, O] = x[N, I] * W^T with W stored [O, I] (PyTorch nn.Linear layout)
//   gemm(false, true, N, O, I, 1.0f, x, I, W, I, 0.0f, y, O);
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

// op(A) is [M, K], op(B) is [K, N], C is [M, N]; lda/ldb/ldc are row strides.
template <typename T>
void gemm(bool trans_a, bool trans_b, Index M, Index N, Index K, T alpha, const T* A, Index lda,
          const T* B, Index ldb, T beta, T* C, Index ldc);

template <typename T>
void gemm_reference(bool trans_a, bool trans_b, Index M, Index N, Index K, T alpha, const T* A,
                    Index lda, const T* B, Index ldb, T beta, T* C, Index ldc);

// Threads BLAS may use (OpenBLAS's and oneDNN's OpenMP threads); set once at start-up with
// core::set_threads, from the thread that will call gemm.
void set_gemm_threads(int n);

}  // namespace erd::nn
