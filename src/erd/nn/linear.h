// File: nn/linear.h
//
// Fully connected layer and ReLU, forward and backward side by side (llm.c style).
// Weights use PyTorch's nn.Linear layout, W [O, I], so checkpoints load into PyTorch
// unchanged: y = x W^T + b. Backward functions accumulate (+=) into every gradient they
// are given; pass nullptr for a gradient that is not wanted (the first layer skips dx).
#pragma once

#include "erd/core/types.h"

namespace erd::nn {

// x: [N, I]  w: [O, I]  b: [O] or nullptr  -> y: [N, O]
template <typename T>
void linear_forward(const T* x, const T* w, const T* b, Index N, Index I, Index O, T* y);

// dy: [N, O] -> dx: [N, I] (+=), dw: [O, I] (+=), db: [O] (+=); any of them may be nullptr.
template <typename T>
void linear_backward(const T* dy, const T* x, const T* w, Index N, Index I, Index O, T* dx, T* dw,
                     T* db);

// y = max(x, 0), elementwise over n values; y may alias x.
template <typename T>
void relu_forward(const T* x, Index n, T* y);
// dx += dy * (y > 0); y is the forward output (the input's sign is the same).
template <typename T>
void relu_backward(const T* dy, const T* y, Index n, T* dx);

}  // namespace erd::nn
