#include "erd/nn/layer_norm.h"

#include <cmath>

namespace erd::nn {

template <typename T>
void layer_norm_forward(const T* x, const T* gamma, const T* beta, Index N, Index D, T* y, T* mean,
                        T* rstd, double eps) {
  for (Index n = 0; n < N; ++n) {
    const T* xr = x + n * D;
    double m = 0.0;
    for (Index d = 0; d < D; ++d) m += xr[d];
    m /= static_cast<double>(D);
    double v = 0.0;
    for (Index d = 0; d < D; ++d) v += (xr[d] - m) * (xr[d] - m);
    const double r = 1.0 / std::sqrt(v / static_cast<double>(D) + eps);
    mean[n] = static_cast<T>(m);
    rstd[n] = static_cast<T>(r);
    T* yr = y + n * D;
    for (Index d = 0; d < D; ++d)
      yr[d] = static_cast<T>((xr[d] - m) * r) * gamma[d] + beta[d];
  }
}

template <typename T>
void layer_norm_backward(const T* dy, const T* x, const T* gamma, const T* mean, const T* rstd,
                         Index N, Index D, T* dx, T* dgamma, T* dbeta) {
  for (Index n = 0; n < N; ++n) {
    const T* xr = x + n * D;
    const T* gr = dy + n * D;
    const double m = mean[n];
    const double r = rstd[n];
    // With xhat = (x - m) r and g = dy * gamma:
    //   dx = r (g - mean(g) - xhat mean(g xhat)).
    double sum_g = 0.0, sum_gx = 0.0;
    for (Index d = 0; d < D; ++d) {
      const double xhat = (xr[d] - m) * r;
      const double g = static_cast<double>(gr[d]) * gamma[d];
      sum_g += g;
      sum_gx += g * xhat;
      if (dgamma) dgamma[d] += static_cast<T>(gr[d] * xhat);
      if (dbeta) dbeta[d] += gr[d];
    }
    if (!dx) continue;
    const double mg = sum_g / static_cast<double>(D);
    const double mgx = sum_gx / static_cast<double>(D);
    T* dr = dx + n * D;
    for (Index d = 0; d < D; ++d) {
      const double xhat = (xr[d] - m) * r;
      dr[d] += static_cast<T>(r * (static_cast<double>(gr[d]) * gamma[d] - mg - xhat * mgx));
    }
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
