// File: nn/conv.h
//
// The image ops of the video networks (docs/spec/video.md 4.6), forward and backward side by side,
// in PyTorch's layouts so that weights and test dumps carry over unchanged: images NCHW, conv
// weights [O, C, K, K] (nn.Conv2d), one bias per output channel.
//
// conv2d in float runs on oneDNN's direct convolution kernels (nn/conv_dnnl.h, the speed the
// detector needs). In double it is im2col + GEMM (nn/gemm.h), the path the gradient checks
// run: the K x K patches of an image become the columns of a [C*K*K, Ho*Wo] matrix, so the
// convolution is W [O, C*K*K] times it; the patches of up to 16 images sit side by side so
// that one GEMM serves them all. The caller owns the column buffer (conv2d_col_size elements
// for the batch it passes, unused in float), sized once before the first step.
// max_pool2d keeps the argmax of every window for its backward; upsample_nearest2x repeats
// each value into a 2x2 block (the coarse heat maps onto the fine grid). Backward functions
// accumulate (+=) into every gradient they are given; nullptr skips one.
//
//   Conv2dShape s{N, 3, 128, 128, 32, 5, 2, 2};          // conv1 of docs/spec/video.md 4.6
//   std::vector<float> col(conv2d_col_size(s));
//   conv2d_forward(x, w, b, s, col.data(), y);            // y: [N, 32, 64, 64]
#pragma once

#include <cstdint>

#include "erd/core/types.h"

namespace erd::nn {

struct Conv2dShape {
  Index N, C, H, W;  // input [N, C, H, W]
  Index O, K;        // O output channels, K x K kernel
  Index stride = 1, pad = 0;
  Index Ho() const { return (H + 2 * pad - K) / stride + 1; }
  Index Wo() const { return (W + 2 * pad - K) / stride + 1; }
};
// Checks the shape (kInvalidArgument with the numbers otherwise).
void check_conv2d(const Conv2dShape& s);
Index conv2d_col_size(const Conv2dShape& s);  // C*K*K * Ho*Wo
// The threads of the float convolution (oneDNN's OpenMP pool; --threads).
void set_conv_threads(int n);

// x [N, C, H, W], w [O, C, K, K], b [O] or nullptr -> y [N, O, Ho, Wo].
template <typename T>
void conv2d_forward(const T* x, const T* w, const T* b, const Conv2dShape& s, T* col, T* y);

// dy [N, O, Ho, Wo] -> dx (+=) [N, C, H, W], dw (+=), db (+=); any may be nullptr.
template <typename T>
void conv2d_backward(const T* dy, const T* x, const T* w, const Conv2dShape& s, T* col, T* dx,
                     T* dw, T* db);

// 2x2 windows, stride 2 (H and W even): x [N, C, H, W] -> y [N, C, H/2, W/2]; argmax [N*C*H/2*W/2]
// holds each window's chosen input index (the first maximum, as PyTorch).
template <typename T>
void max_pool2_forward(const T* x, Index N, Index C, Index H, Index W, T* y, std::int32_t* argmax);
template <typename T>
void max_pool2_backward(const T* dy, const std::int32_t* argmax, Index N, Index C, Index H, Index W,
                        T* dx);

// x [N, C, H, W] -> y [N, C, 2H, 2W], each value repeated into its 2x2 block.
template <typename T>
void upsample_nearest2x_forward(const T* x, Index N, Index C, Index H, Index W, T* y);
template <typename T>
void upsample_nearest2x_backward(const T* dy, Index N, Index C, Index H, Index W, T* dx);

}  // namespace erd::nn
