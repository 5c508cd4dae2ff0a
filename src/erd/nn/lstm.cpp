#include "erd/nn/lstm.h"

#include <algorithm>
#include <cstring>

#include <Eigen/Core>

#include "erd/nn/gemm.h"

namespace erd::nn {
namespace {

template <typename T>
using Arr = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
template <typename T>
using CArr = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

}  // namespace

template <typename T>
void lstm_forward(const T* x, const LstmParams<T>& p, Index steps, Index B, Index D, Index H,
                  const T* h0, const T* c0, const LstmCache<T>& cache) {
  const Index G = 4 * H;
  // Input projection of every step at once: gates = x W_ih^T + b.
  for (Index r = 0; r < steps * B; ++r) std::memcpy(cache.gates + r * G, p.b, sizeof(T) * G);
  gemm<T>(false, true, steps * B, G, D, T(1), x, D, p.w_ih, D, T(1), cache.gates, G);

  const Eigen::Array<T, Eigen::Dynamic, 1> zeros = Eigen::Array<T, Eigen::Dynamic, 1>::Zero(H);
  for (Index t = 0; t < steps; ++t) {
    T* pre = cache.gates + t * B * G;
    const T* h_prev = t > 0 ? cache.h + (t - 1) * B * H : h0;
    const T* c_prev = t > 0 ? cache.c + (t - 1) * B * H : c0;
    if (h_prev) gemm<T>(false, true, B, G, H, T(1), h_prev, H, p.w_hh, H, T(1), pre, G);
    for (Index b = 0; b < B; ++b) {
      T* gb = pre + b * G;
      Arr<T> ai(gb, H), af(gb + H, H), ag(gb + 2 * H, H), ao(gb + 3 * H, H);
      const CArr<T> cp(c_prev ? c_prev + b * H : zeros.data(), H);
      Arr<T> c(cache.c + (t * B + b) * H, H);
      Arr<T> tc(cache.tanh_c + (t * B + b) * H, H);
      Arr<T> h(cache.h + (t * B + b) * H, H);
      if (p.peep) {
        ai += CArr<T>(p.peep, H) * cp;
        af += CArr<T>(p.peep + H, H) * cp;
      }
      ai = ai.logistic();
      af = af.logistic();
      ag = ag.tanh();
      c = af * cp + ai * ag;
      if (p.peep) ao += CArr<T>(p.peep + 2 * H, H) * c;
      ao = ao.logistic();
      tc = c.tanh();
      h = ao * tc;
    }
  }
}

template <typename T>
void lstm_backward_begin(Index steps, Index B, Index H, T* scratch) {
  T* carry = scratch + steps * B * 4 * H;
  std::fill(carry, carry + 2 * B * H, T(0));
}

template <typename T>
void lstm_backward_step(const T* dh_t, Index t, const LstmParams<T>& p, Index steps, Index B,
                        Index H, const T* c0, const LstmCache<T>& cache, T recurrent_clip,
                        bool last, T* scratch, const LstmGrads<T>& g) {
  const Index G = 4 * H;
  T* dh_next = scratch + steps * B * G;  // [B, H] carried to step t-1
  T* dc_next = dh_next + B * H;          // [B, H]
  const Eigen::Array<T, Eigen::Dynamic, 1> zeros = Eigen::Array<T, Eigen::Dynamic, 1>::Zero(H);
  const T* c_prev = t > 0 ? cache.c + (t - 1) * B * H : c0;
  T* dpre = scratch + t * B * G;
  for (Index b = 0; b < B; ++b) {
    const T* gb = cache.gates + (t * B + b) * G;
    const CArr<T> i(gb, H), f(gb + H, H), gg(gb + 2 * H, H), o(gb + 3 * H, H);
    const CArr<T> c(cache.c + (t * B + b) * H, H);
    const CArr<T> tc(cache.tanh_c + (t * B + b) * H, H);
    const CArr<T> cp(c_prev ? c_prev + b * H : zeros.data(), H);
    Arr<T> dhb(dh_next + b * H, H);  // holds dh from step t+1; becomes the total dh
    Arr<T> dcb(dc_next + b * H, H);
    dhb += CArr<T>(dh_t + b * H, H);
    T* db_ = dpre + b * G;
    Arr<T> dpi(db_, H), dpf(db_ + H, H), dpg(db_ + 2 * H, H), dpo(db_ + 3 * H, H);
    dpo = dhb * tc * o * (T(1) - o);
    dcb += dhb * o * (T(1) - tc * tc);
    if (p.peep) dcb += dpo * CArr<T>(p.peep + 2 * H, H);
    dpi = dcb * gg * i * (T(1) - i);
    dpf = dcb * cp * f * (T(1) - f);
    dpg = dcb * i * (T(1) - gg * gg);
    // dc for step t-1: through the forget gate and the input/forget peepholes.
    dcb = dcb * f;
    if (p.peep) {
      dcb += dpi * CArr<T>(p.peep, H) + dpf * CArr<T>(p.peep + H, H);
      Arr<T>(g.peep, H) += dpi * cp;
      Arr<T>(g.peep + H, H) += dpf * cp;
      Arr<T>(g.peep + 2 * H, H) += dpo * c;
    }
  }
  if (last) return;  // nothing flows into h0 and c0, or past the truncation
  // dh for step t-1: through the recurrent weights.
  gemm<T>(false, false, B, H, G, T(1), dpre, G, p.w_hh, H, T(0), dh_next, H);
  if (recurrent_clip > T(0)) {
    for (Index k = 0; k < 2 * B * H; ++k) {
      dh_next[k] = std::clamp(dh_next[k], -recurrent_clip, recurrent_clip);
    }
  }
}

template <typename T>
void lstm_backward_weights(const T* x, const LstmParams<T>& p, Index steps, Index first, Index B,
                           Index D, Index H, const T* h0, const LstmCache<T>& cache,
                           const T* scratch, const LstmGrads<T>& g, T* dx) {
  const Index G = 4 * H;
  // w_hh sees h_{t-1}: rows first+1..T-1 of dpre against h first..T-2, plus step `first`
  // against h_{first-1} (h0 at step 0, if given).
  const Index kept = steps - first;
  const T* dpre_kept = scratch + first * B * G;
  gemm<T>(true, false, G, H, (kept - 1) * B, T(1), dpre_kept + B * G, G, cache.h + first * B * H, H,
          T(1), g.w_hh, H);
  const T* h_before = first > 0 ? cache.h + (first - 1) * B * H : h0;
  if (h_before) gemm<T>(true, false, G, H, B, T(1), dpre_kept, G, h_before, H, T(1), g.w_hh, H);
  gemm<T>(true, false, G, D, kept * B, T(1), dpre_kept, G, x + first * B * D, D, T(1), g.w_ih, D);
  for (Index r = 0; r < kept * B; ++r) {
    Arr<T>(g.b, G) += CArr<T>(dpre_kept + r * G, G);
  }
  if (dx)
    gemm<T>(false, false, kept * B, D, G, T(1), dpre_kept, G, p.w_ih, D, T(1), dx + first * B * D,
            D);
}

template <typename T>
void lstm_backward(const T* dh, const T* x, const LstmParams<T>& p, Index steps, Index B, Index D,
                   Index H, const T* h0, const T* c0, const LstmCache<T>& cache, T recurrent_clip,
                   Index truncate, T* scratch, const LstmGrads<T>& g, T* dx) {
  const Index first = lstm_first_kept_step(steps, truncate);
  lstm_backward_begin(steps, B, H, scratch);
  for (Index t = steps - 1; t >= first; --t) {
    lstm_backward_step(dh + t * B * H, t, p, steps, B, H, c0, cache, recurrent_clip, t == first,
                       scratch, g);
  }
  // The weight gradients (and dx) of all kept steps at once.
  lstm_backward_weights(x, p, steps, first, B, D, H, h0, cache, scratch, g, dx);
}

template void lstm_forward<float>(const float*, const LstmParams<float>&, Index, Index, Index,
                                  Index, const float*, const float*, const LstmCache<float>&);
template void lstm_forward<double>(const double*, const LstmParams<double>&, Index, Index, Index,
                                   Index, const double*, const double*, const LstmCache<double>&);
template void lstm_backward<float>(const float*, const float*, const LstmParams<float>&, Index,
                                   Index, Index, Index, const float*, const float*,
                                   const LstmCache<float>&, float, Index, float*,
                                   const LstmGrads<float>&, float*);
template void lstm_backward<double>(const double*, const double*, const LstmParams<double>&, Index,
                                    Index, Index, Index, const double*, const double*,
                                    const LstmCache<double>&, double, Index, double*,
                                    const LstmGrads<double>&, double*);

#define ERD_LSTM_STEPWISE(T)                                                                      \
  template void lstm_backward_begin<T>(Index, Index, Index, T*);                                  \
  template void lstm_backward_step<T>(const T*, Index, const LstmParams<T>&, Index, Index, Index, \
                                      const T*, const LstmCache<T>&, T, bool, T*,                 \
                                      const LstmGrads<T>&);                                       \
  template void lstm_backward_weights<T>(const T*, const LstmParams<T>&, Index, Index, Index,     \
                                         Index, Index, const T*, const LstmCache<T>&, const T*,   \
                                         const LstmGrads<T>&, T*);
ERD_LSTM_STEPWISE(float)
ERD_LSTM_STEPWISE(double)
#undef ERD_LSTM_STEPWISE

}  // namespace erd::nn
