// File: nn/layer_norm.h
//
// Layer normalisation over the last axis (Ba et al. 2016; PyTorch's nn.LayerNorm(D)):
//   y = (x - mean) / sqrt(var + eps) * gamma + beta,   mean and var over the D values of a row
// (var is the population variance). The forward pass keeps each row's mean and 1/std for the
// backward pass. Backward accumulates (+=) like every op in nn/.
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

inline constexpr double kLayerNormEps = 1e-5;

// x, y: [N, D]; gamma, beta: [D]; mean, rstd: [N] (written). y may not alias x.
template <typename T>
void layer_norm_forward(const T* x, const T* gamma, const T* beta, Index N, Index D, T* y, T* mean,
                        T* rstd, double eps = kLayerNormEps);

// dy: [N, D] -> dx (+=), dgamma (+=), dbeta (+=); any gradient may be nullptr.
template <typename T>
void layer_norm_backward(const T* dy, const T* x, const T* gamma, const T* mean, const T* rstd,
                         Index N, Index D, T* dx, T* dgamma, T* dbeta);

}  // namespace erd::nn
