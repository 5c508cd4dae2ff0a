// File: core/types.h
//
// The one index type of the project. Sizes and indices are signed 64-bit, like
// Eigen::Index and ATen; conversion to BLAS `int` happens only inside nn::gemm.
#pragma once

#include <cstddef>

namespace erd {

using Index = std::ptrdiff_t;

}  // namespace erd
