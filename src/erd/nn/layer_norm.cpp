#include "erd/nn/layer_norm.h"

#include <cmath>

#include "erd/nn/lane_sum.h"

namespace erd::nn {

// Rows are short (the all-MLP normalises 48 values) and there are many of them (50 frames x
// 256 windows x 48 blocks a step), so the row sums decide the speed: lane_sum vectorises them.

template <typename T>
void layer_norm_forward(const T* x, const T* gamma, const T* beta, Index N, Index D, T* y, T* mean,
                        T* rstd, double eps) {
  const T inv_d = T(1) / static_cast<T>(D);
  for (Index n = 0; n < N; ++n) {
    const T* xr = x + n * D;
    const T m = lane_sum<T>(D, [xr](Index d) { return xr[d]; }) * inv_d;
    // Two passes (mean, then the centred squares): no cancellation for rows far from 0.
    const T v = lane_sum<T>(D, [xr, m](Index d) { return (xr[d] - m) * (xr[d] - m); }) * inv_d;
    const T r = T(1) / std::sqrt(v + static_cast<T>(eps));
    mean[n] = m;
    rstd[n] = r;
    T* yr = y + n * D;
    for (Index d = 0; d < D; ++d) yr[d] = (xr[d] - m) * r * gamma[d] + beta[d];
  }
}

template <typename T>
void layer_norm_backward(const T* dy, const T* x, const T* gamma, const T* mean, const T* rstd,
                         Index N, Index D, T* dx, T* dgamma, T* dbeta) {
  const T inv_d = T(1) / static_cast<T>(D);
  for (Index n = 0; n < N; ++n) {
    const T* xr = x + n * D;
    const T* gr = dy + n * D;
    const T m = mean[n];
    const T r = rstd[n];
    if (dgamma) {
      for (Index d = 0; d < D; ++d) dgamma[d] += gr[d] * ((xr[d] - m) * r);
    }
    if (dbeta) {
      for (Index d = 0; d < D; ++d) dbeta[d] += gr[d];
    }
    if (!dx) continue;
    // With xhat = (x - m) r and g = dy * gamma:
    //   dx = r (g - mean(g) - xhat mean(g xhat)).
    const T mg = lane_sum<T>(D, [gr, gamma](Index d) { return gr[d] * gamma[d]; }) * inv_d;
    const T mgx = lane_sum<T>(D, [gr, gamma, xr, m,
                                  r](Index d) { return gr[d] * gamma[d] * ((xr[d] - m) * r); }) *
                  inv_d;
    T* dr = dx + n * D;
    for (Index d = 0; d < D; ++d) dr[d] += r * (gr[d] * gamma[d] - mg - (xr[d] - m) * r * mgx);
  }
}

template void layer_norm_forward<float>(const float*, const float*, const float*, Index, Index,
                                        float*, float*, float*, double);
template void layer_norm_forward<double>(const double*, const double*, const double*, Index, Index,
                                         double*, double*, double*, double);
template void layer_norm_backward<float>(const float*, const float*, const float*, const float*,
                                         const float*, Index, Index, float*, float*, float*);
template void layer_norm_backward<double>(const double*, const double*, const double*,
                                          const double*, const double*, Index, Index, double*,
                                          double*, double*);

}  // namespace erd::nn
