#include "erd/nn/linear.h"

#include "erd/nn/gemm.h"

namespace erd::nn {

template <typename T>
void linear_forward(const T* x, const T* w, const T* b, Index N, Index I, Index O, T* y) {
  if (b) {
    for (Index n = 0; n < N; ++n) {
      for (Index o = 0; o < O; ++o) y[n * O + o] = b[o];
    }
  }
  gemm<T>(false, true, N, O, I, T(1), x, I, w, I, b ? T(1) : T(0), y, O);
}

template <typename T>
void linear_backward(const T* dy, const T* x, const T* w, Index N, Index I, Index O, T* dx, T* dw,
                     T* db) {
  if (dx) gemm<T>(false, false, N, I, O, T(1), dy, O, w, I, T(1), dx, I);
  if (dw) gemm<T>(true, false, O, I, N, T(1), dy, O, x, I, T(1), dw, I);
  if (db) {
    for (Index n = 0; n < N; ++n) {
      for (Index o = 0; o < O; ++o) db[o] += dy[n * O + o];
    }
  }
}

template <typename T>
void relu_forward(const T* x, Index n, T* y) {
  for (Index i = 0; i < n; ++i) y[i] = x[i] > T(0) ? x[i] : T(0);
}

template <typename T>
void relu_backward(const T* dy, const T* y, Index n, T* dx) {
  for (Index i = 0; i < n; ++i) dx[i] += y[i] > T(0) ? dy[i] : T(0);
}

template void linear_forward<float>(const float*, const float*, const float*, Index, Index, Index,
                                    float*);
template void linear_forward<double>(const double*, const double*, const double*, Index, Index,
                                     Index, double*);
template void linear_backward<float>(const float*, const float*, const float*, Index, Index, Index,
                                     float*, float*, float*);
template void linear_backward<double>(const double*, const double*, const double*, Index, Index,
                                      Index, double*, double*, double*);
template void relu_forward<float>(const float*, Index, float*);
template void relu_forward<double>(const double*, Index, double*);
template void relu_backward<float>(const float*, const float*, Index, float*);
template void relu_backward<double>(const double*, const double*, Index, double*);

}  // namespace erd::nn
