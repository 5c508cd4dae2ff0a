// File: nn/lstm.h
//
// One LSTM layer over a time-major batch, forward and backward (BPTT), with optional
// peepholes: the cell of the SRNN/ERD re-implementation (protocol.md 7.3),
//   i = s(W_i x + U_i h + v_i * c + b_i)     f = s(W_f x + U_f h + v_f * c + b_f)
//   g = tanh(W_g x + U_g h + b_g)            c' = f * c + i * g
//   o = s(W_o x + U_o h + v_o * c' + b_o)    h' = o * tanh(c')
// (the output peephole sees the new cell). Without peepholes this is PyTorch's nn.LSTM.
//
// Layout, PyTorch's: gate blocks in the order i, f, g, o; w_ih [4H, D], w_hh [4H, H],
// one bias b [4H] (PyTorch's bias_ih + bias_hh), peepholes [3H] = (v_i, v_f, v_o).
//
// The work is shaped into large GEMMs (style.md 2.6): the input projection of all T steps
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
// Theano's scan(truncate_gradient=k) of the reference does (protocol.md 7.5: k = 100): the
// earlier steps contribute nothing to the weight gradients and get no dx, and the first
// kept step treats the state it starts from as a constant. 0 (or >= steps) is full BPTT.
// Gradients with respect to h0 and c0 are not computed.
template <typename T>
void lstm_backward(const T* dh, const T* x, const LstmParams<T>& p, Index steps, Index B, Index D,
                   Index H, const T* h0, const T* c0, const LstmCache<T>& cache, T recurrent_clip,
                   Index truncate, T* scratch, const LstmGrads<T>& g, T* dx);

constexpr Index lstm_scratch_size(Index steps, Index B, Index H) {
  return steps * B * 4 * H + 2 * B * H;
}

}  // namespace erd::nn
