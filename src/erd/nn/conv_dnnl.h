// File: nn/conv_dnnl.h
//
// The float convolution of nn/conv.h on oneDNN (Debian libdnnl-dev, the library PyTorch's CPU
// convolutions run on): direct JIT kernels for the machine's vector unit instead of
// im2col + GEMM, which spends as long copying patches as multiplying (bench_pose_cnn). Same
// contract as conv2d_forward / conv2d_backward: plain NCHW / OIHW buffers in and out, backward
// accumulating (+=). Internal to nn/conv.cpp; double stays on im2col, the path the gradient
// checks run in.
//
// Each shape gets its primitives and blocked working buffers made once and kept, per thread
// (a layer's first call JIT-compiles its kernels; later calls only reorder and run).
#pragma once

#include "erd/nn/conv.h"

namespace erd::nn::detail {

void dnnl_conv2d_forward(const float* x, const float* w, const float* b, const Conv2dShape& s,
                         float* y);
void dnnl_conv2d_backward(const float* dy, const float* x, const float* w, const Conv2dShape& s,
                          float* dx, float* dw, float* db);
// The OpenMP threads oneDNN runs on (it does not read --threads by itself).
void dnnl_set_threads(int n);

}  // namespace erd::nn::detail
