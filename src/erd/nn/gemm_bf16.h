// File: nn/gemm_bf16.h
//
// gemm<float>'s path under Precision::kBf16 (nn/precision.h); call gemm, not this. Same
// contract as gemm, with M, N, K > 0: the operands are rounded to BF16 (or read from the
// calling thread's live Bf16Weights), the products accumulate in F32.
#pragma once

#include "erd/core/types.h"

namespace erd::nn::detail {

void gemm_bf16(bool trans_a, bool trans_b, Index M, Index N, Index K, float alpha, const float* A,
               Index lda, const float* B, Index ldb, float beta, float* C, Index ldc);

}  // namespace erd::nn::detail
