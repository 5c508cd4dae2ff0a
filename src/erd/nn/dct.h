// File: nn/dct.h
//
// The orthonormal DCT-II as a fixed matrix (the trajectory basis of LTD, HisRepItself and
// siMLPe): C[k][i] = w_k cos(pi (i + 1/2) k / N), w_0 = sqrt(1/N), w_k = sqrt(2/N). C is
// orthogonal, so the inverse transform is C^T. Applied along time to [N, ...] data it is one
// GEMM.
#pragma once

#include <vector>

#include "erd/core/types.h"

namespace erd::nn {

// Row-major [N, N], computed in double.
std::vector<double> dct_matrix(Index n);

}  // namespace erd::nn
