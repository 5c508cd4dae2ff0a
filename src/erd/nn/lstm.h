// File: nn/lstm.h
//
// One LSTM layer over a time-major batch, forward and backward (BPTT), with optional
// peepholes: the cell of the SRNN/ERD re-implementation (docs/spec/protocol.md 7.3),
//   i = s(W_i x + U_i h + v_i * c + b_i)     f = s(W_f x + U_f h + v_f * c + b_f)
//   g = tanh(W_g x + U_g h + b_g)            c' = f * c + i * g
//   o = s(W_o x + U_o h + v_o * c' + b_o)    h' = o * tanh(c')
// (the output peephole sees the new cell). Without peepholes this is PyTorch's nn.LSTM.
//
// Layout, PyTorch's: gate blocks in the order i, f, g, o; w_ih [4H, D], w_hh [4H, H],
// one bias b [4H] (PyTorch's bias_ih + bias_hh), peepholes [3H] = (v_i, v_f, v_o).
//
// The work is shaped into large GEMMs (docs/style.md 2): the input projection of all T steps
// is one [T*B, D] x [D, 4H] product, only the recurrent product is per step, and in
// backward the weight gradients of all steps are one GEMM each at the end. Derivation:
// docs/lstm_backward.md.
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

template <typename T>
struct LstmParams {
  const T* w_ih;  // [4H, D]
  const T* w_hh;  // [4H, H]
  const T* b;     // [4H]
  const T* peep;  // [3H] or nullptr (no peepholes)
};

template <typename T>
struct LstmGrads {  // accumulated (+=); all non-null
  T* w_ih;
  T* w_hh;
  T* b;
  T* peep;  // nullptr iff LstmParams::peep is
};

// What forward keeps for backward; the caller owns the memory.
template <typename T>
struct LstmCache {
  T* gates;   // [T, B, 4H] activated i, f, g, o
  T* c;       // [T, B, H] cell after each step
  T* tanh_c;  // [T, B, H]
  T* h;       // [T, B, H] the layer's output
};

// x: [T, B, D]; h0, c0: [B, H] initial state, nullptr for zeros -> cache (h is the output;
// the final state is h[T-1], c[T-1]).
template <typename T>
void lstm_forward(const T* x, const LstmParams<T>& p, Index steps, Index B, Index D, Index H,
                  const T* h0, const T* c0, const LstmCache<T>& cache);

// dh: [T, B, H] gradient of the loss with respect to the outputs h. scratch: T*B*4H + 2*B*H
// values. dx: [T, B, D] (+=) or nullptr. recurrent_clip > 0 clips the gradient carried to
// the previous step's h and c elementwise to [-clip, clip] (the reference's g_clip);
// 0 disables it. truncate > 0 back-propagates through the last `truncate` steps only, as
// Theano's scan(truncate_gradient=k) of the reference does (docs/spec/protocol.md 7.5: k = 100):
// the earlier steps contribute nothing to the weight gradients and get no dx, and the first kept
// step treats the state it starts from as a constant. 0 (or >= steps) is full BPTT. Gradients with
// respect to h0 and c0 are not computed.
template <typename T>
void lstm_backward(const T* dh, const T* x, const LstmParams<T>& p, Index steps, Index B, Index D,
                   Index H, const T* h0, const T* c0, const LstmCache<T>& cache, T recurrent_clip,
                   Index truncate, T* scratch, const LstmGrads<T>& g, T* dx);

constexpr Index lstm_scratch_size(Index steps, Index B, Index H) {
  return steps * B * 4 * H + 2 * B * H;
}

// The first step lstm_backward back-propagates through under `truncate`.
constexpr Index lstm_first_kept_step(Index steps, Index truncate) {
  return truncate > 0 && truncate < steps ? steps - truncate : 0;
}

// lstm_backward in pieces, for callers whose input at step t depends on outputs of earlier
// steps (the ERD fed its own predictions, models/erd.h) and so must finish step t + 1, above
// and below this layer, before step t. lstm_backward is begin, then step for t = T-1 down to
// the first kept step (last = true there), then weights; scratch as for lstm_backward.
// begin: clears the gradient carried between steps.
template <typename T>
void lstm_backward_begin(Index steps, Index B, Index H, T* scratch);
// step: dh_t [B, H], the gradient at step t's outputs from above; keeps the pre-activation
// gradients of step t in scratch (read back by lstm_step_dpre), accumulates the peephole
// gradients, and unless `last` carries dh and dc to step t - 1 (clipped as lstm_backward).
template <typename T>
void lstm_backward_step(const T* dh_t, Index t, const LstmParams<T>& p, Index steps, Index B,
                        Index H, const T* c0, const LstmCache<T>& cache, T recurrent_clip,
                        bool last, T* scratch, const LstmGrads<T>& g);
// weights: the w_ih, w_hh and bias gradients of steps [first, steps) in one GEMM each, and
// dx (+=) of those steps unless nullptr.
template <typename T>
void lstm_backward_weights(const T* x, const LstmParams<T>& p, Index steps, Index first, Index B,
                           Index D, Index H, const T* h0, const LstmCache<T>& cache,
                           const T* scratch, const LstmGrads<T>& g, T* dx);
// Step t's pre-activation gradients [B, 4H] inside scratch, after lstm_backward_step.
template <typename T>
const T* lstm_step_dpre(const T* scratch, Index t, Index B, Index H) {
  return scratch + t * B * 4 * H;
}

}  // namespace erd::nn
