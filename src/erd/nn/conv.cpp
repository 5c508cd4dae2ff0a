#include "erd/nn/conv.h"

#include <emmintrin.h>

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/nn/conv_dnnl.h"
#include "erd/nn/gemm.h"

namespace erd::nn {
namespace {

// Images per GEMM: the patches of nb images side by side make one [O, C*K*K] x
// [C*K*K, nb*Ho*Wo] product instead of nb thin ones (the 16 x 16 layers of the detector have
// only 256 columns per image), as many as keep the column block within kColumnBudget elements:
// a block far beyond the caches makes im2col and the GEMM memory-bound. Measured on the
// detector (bench_pose_cnn, AVX-512 EPYC, images/s training / inference): 1 thread, one image
// per GEMM 63 / 193, this budget 61 / 187, 16 images 49 / 149; 2 threads, one image 70 / 197,
// this budget 71 / 226.
constexpr Index kMaxChunk = 16;
constexpr Index kColumnBudget = Index(1) << 20;
Index chunk_of(const Conv2dShape& s) {
  const Index per_image = s.C * s.K * s.K * s.Ho() * s.Wo();
  return std::clamp<Index>(kColumnBudget / per_image, 1, std::min(s.N, kMaxChunk));
}

// Image j's block of col [C*K*K, ld]: row (c, ki, kj), column j*Ho*Wo + (oy, ox) holds
// x[c, oy*s - p + ki, ox*s - p + kj] (0 outside the image).
template <typename T>
void im2col(const T* x, const Conv2dShape& s, Index ld, T* col) {
  const Index Ho = s.Ho(), Wo = s.Wo();
  for (Index c = 0; c < s.C; ++c) {
    for (Index ki = 0; ki < s.K; ++ki) {
      for (Index kj = 0; kj < s.K; ++kj) {
        T* row = col + ((c * s.K + ki) * s.K + kj) * ld;
        for (Index oy = 0; oy < Ho; ++oy) {
          const Index iy = oy * s.stride - s.pad + ki;
          T* out = row + oy * Wo;
          if (iy < 0 || iy >= s.H) {
            std::memset(out, 0, sizeof(T) * static_cast<std::size_t>(Wo));
            continue;
          }
          const T* in = x + (c * s.H + iy) * s.W;
          for (Index ox = 0; ox < Wo; ++ox) {
            const Index ix = ox * s.stride - s.pad + kj;
            out[ox] = ix >= 0 && ix < s.W ? in[ix] : T(0);
          }
        }
      }
    }
  }
}

// The adjoint of im2col: every entry of image j's block is added back to the pixel it came from.
template <typename T>
void col2im_add(const T* col, const Conv2dShape& s, Index ld, T* dx) {
  const Index Ho = s.Ho(), Wo = s.Wo();
  for (Index c = 0; c < s.C; ++c) {
    for (Index ki = 0; ki < s.K; ++ki) {
      for (Index kj = 0; kj < s.K; ++kj) {
        const T* row = col + ((c * s.K + ki) * s.K + kj) * ld;
        for (Index oy = 0; oy < Ho; ++oy) {
          const Index iy = oy * s.stride - s.pad + ki;
          if (iy < 0 || iy >= s.H) continue;
          T* out = dx + (c * s.H + iy) * s.W;
          for (Index ox = 0; ox < Wo; ++ox) {
            const Index ix = ox * s.stride - s.pad + kj;
            if (ix >= 0 && ix < s.W) out[ix] += row[oy * Wo + ox];
          }
        }
      }
    }
  }
}

// One output row of the 2x2 max pool from input rows r0 and r1: each window's first maximum in
// row order (PyTorch's tie rule), i.e. the first maximum of each row's pair, the lower row's
// only when strictly greater; argmax is the plane index row + offset.
template <typename T>
void pool_row_from(Index from, const T* r0, const T* r1, Index Wo, std::int32_t row, std::int32_t w,
                   T* out, std::int32_t* arg) {
  for (Index ox = from; ox < Wo; ++ox) {
    const T a = r0[2 * ox], b = r0[2 * ox + 1], c = r1[2 * ox], d = r1[2 * ox + 1];
    const T m0 = b > a ? b : a, m1 = d > c ? d : c;
    out[ox] = m1 > m0 ? m1 : m0;
    arg[ox] = row + 2 * static_cast<std::int32_t>(ox) + (m1 > m0 ? w + (d > c) : (b > a));
  }
}

template <typename T>
void pool_row(const T* r0, const T* r1, Index Wo, std::int32_t row, std::int32_t w, T* out,
              std::int32_t* arg) {
  pool_row_from<T>(0, r0, r1, Wo, row, w, out, arg);
}

// The same four outputs at a time in SSE2 (the baseline x86-64 ISA the build targets; GCC does
// not vectorise the stride-2 selects by itself, and the pool after conv1 reads 8 MB a batch).
template <>
void pool_row<float>(const float* r0, const float* r1, Index Wo, std::int32_t row, std::int32_t w,
                     float* out, std::int32_t* arg) {
  auto select = [](__m128 mask, __m128 yes, __m128 no) {
    return _mm_or_ps(_mm_and_ps(mask, yes), _mm_andnot_ps(mask, no));
  };
  const __m128i one = _mm_set1_epi32(1), lanes = _mm_set_epi32(6, 4, 2, 0);
  const __m128i width = _mm_set1_epi32(w);
  Index ox = 0;
  for (; ox + 4 <= Wo; ox += 4) {
    const __m128 top0 = _mm_loadu_ps(r0 + 2 * ox), top1 = _mm_loadu_ps(r0 + 2 * ox + 4);
    const __m128 bot0 = _mm_loadu_ps(r1 + 2 * ox), bot1 = _mm_loadu_ps(r1 + 2 * ox + 4);
    const __m128 a = _mm_shuffle_ps(top0, top1, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 b = _mm_shuffle_ps(top0, top1, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 c = _mm_shuffle_ps(bot0, bot1, _MM_SHUFFLE(2, 0, 2, 0));
    const __m128 d = _mm_shuffle_ps(bot0, bot1, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128 gb = _mm_cmpgt_ps(b, a), gd = _mm_cmpgt_ps(d, c);
    const __m128 m0 = select(gb, b, a), m1 = select(gd, d, c);
    const __m128 lower = _mm_cmpgt_ps(m1, m0);
    _mm_storeu_ps(out + ox, select(lower, m1, m0));
    const __m128i i0 = _mm_and_si128(_mm_castps_si128(gb), one);
    const __m128i i1 = _mm_add_epi32(_mm_and_si128(_mm_castps_si128(gd), one), width);
    const __m128i pick = _mm_castps_si128(lower);
    const __m128i off = _mm_or_si128(_mm_and_si128(pick, i1), _mm_andnot_si128(pick, i0));
    const __m128i base =
        _mm_add_epi32(_mm_set1_epi32(row + 2 * static_cast<std::int32_t>(ox)), lanes);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(arg + ox), _mm_add_epi32(base, off));
  }
  pool_row_from<float>(ox, r0, r1, Wo, row, w, out, arg);
}

}  // namespace

void set_conv_threads(int n) { detail::dnnl_set_threads(n); }

void check_conv2d(const Conv2dShape& s) {
  ERD_CHECK(s.N >= 1 && s.C >= 1 && s.H >= 1 && s.W >= 1 && s.O >= 1 && s.K >= 1 && s.stride >= 1 &&
                s.pad >= 0 && s.H + 2 * s.pad >= s.K && s.W + 2 * s.pad >= s.K,
            ErrorKind::kInvalidArgument, "conv2d: bad shape N ", s.N, " C ", s.C, " H ", s.H, " W ",
            s.W, " O ", s.O, " K ", s.K, " stride ", s.stride, " pad ", s.pad);
}

Index conv2d_col_size(const Conv2dShape& s) {
  check_conv2d(s);
  // The patches of one chunk of images and the product's [O, nb*Ho*Wo] staging block.
  return (s.C * s.K * s.K + s.O) * chunk_of(s) * s.Ho() * s.Wo();
}

template <typename T>
void conv2d_forward(const T* x, const T* w, const T* b, const Conv2dShape& s, T* col, T* y) {
  check_conv2d(s);
  if constexpr (std::is_same_v<T, float>) {
    detail::dnnl_conv2d_forward(x, w, b, s, y);
    return;
  }
  const Index P = s.Ho() * s.Wo(), CKK = s.C * s.K * s.K, in_size = s.C * s.H * s.W;
  const Index chunk = chunk_of(s);
  for (Index n0 = 0; n0 < s.N; n0 += chunk) {
    const Index nb = std::min(chunk, s.N - n0), ld = nb * P;
    T* stage = col + CKK * ld;
    core::parallel_for(nb, [&](Index j) { im2col(x + (n0 + j) * in_size, s, ld, col + j * P); });
    // stage [O, nb*P] = W [O, CKK] * col [CKK, nb*P], then each image's block to y [n, O, P].
    gemm(false, false, s.O, ld, CKK, T(1), w, CKK, col, ld, T(0), stage, ld);
    for (Index j = 0; j < nb; ++j) {
      T* yn = y + (n0 + j) * s.O * P;
      for (Index o = 0; o < s.O; ++o) {
        const T* from = stage + o * ld + j * P;
        const T bias = b != nullptr ? b[o] : T(0);
        for (Index p = 0; p < P; ++p) yn[o * P + p] = from[p] + bias;
      }
    }
  }
}

template <typename T>
void conv2d_backward(const T* dy, const T* x, const T* w, const Conv2dShape& s, T* col, T* dx,
                     T* dw, T* db) {
  check_conv2d(s);
  if constexpr (std::is_same_v<T, float>) {
    detail::dnnl_conv2d_backward(dy, x, w, s, dx, dw, db);
    return;
  }
  const Index P = s.Ho() * s.Wo(), CKK = s.C * s.K * s.K, in_size = s.C * s.H * s.W;
  const Index chunk = chunk_of(s);
  for (Index n0 = 0; n0 < s.N; n0 += chunk) {
    const Index nb = std::min(chunk, s.N - n0), ld = nb * P;
    T* stage = col + CKK * ld;
    // The chunk's output gradient as one [O, nb*P] matrix, the layout of the forward product.
    for (Index j = 0; j < nb; ++j) {
      const T* dyn = dy + (n0 + j) * s.O * P;
      for (Index o = 0; o < s.O; ++o) {
        std::memcpy(stage + o * ld + j * P, dyn + o * P, sizeof(T) * static_cast<std::size_t>(P));
        if (db != nullptr)
          for (Index p = 0; p < P; ++p) db[o] += dyn[o * P + p];
      }
    }
    if (dw != nullptr) {
      core::parallel_for(nb, [&](Index j) { im2col(x + (n0 + j) * in_size, s, ld, col + j * P); });
      // dW [O, CKK] += dy [O, nb*P] * col^T [nb*P, CKK]
      gemm(false, true, s.O, CKK, ld, T(1), stage, ld, col, ld, T(1), dw, CKK);
    }
    if (dx != nullptr) {
      // dcol [CKK, nb*P] = W^T [CKK, O] * dy [O, nb*P], then back onto each image's pixels.
      gemm(true, false, CKK, ld, s.O, T(1), w, CKK, stage, ld, T(0), col, ld);
      core::parallel_for(nb,
                         [&](Index j) { col2im_add(col + j * P, s, ld, dx + (n0 + j) * in_size); });
    }
  }
}

template <typename T>
void max_pool2_forward(const T* x, Index N, Index C, Index H, Index W, T* y, std::int32_t* argmax) {
  ERD_CHECK(H % 2 == 0 && W % 2 == 0 && H >= 2 && W >= 2, ErrorKind::kInvalidArgument,
            "max_pool2: the image must have even sides, got ", H, "x", W);
  const Index Ho = H / 2, Wo = W / 2;
  for (Index nc = 0; nc < N * C; ++nc) {
    for (Index oy = 0; oy < Ho; ++oy) {
      const T* r0 = x + nc * H * W + 2 * oy * W;
      pool_row(r0, r0 + W, Wo, static_cast<std::int32_t>(2 * oy * W), static_cast<std::int32_t>(W),
               y + (nc * Ho + oy) * Wo, argmax + (nc * Ho + oy) * Wo);
    }
  }
}

template <typename T>
void max_pool2_backward(const T* dy, const std::int32_t* argmax, Index N, Index C, Index H, Index W,
                        T* dx) {
  const Index P = (H / 2) * (W / 2);
  for (Index nc = 0; nc < N * C; ++nc)
    for (Index p = 0; p < P; ++p) dx[nc * H * W + argmax[nc * P + p]] += dy[nc * P + p];
}

template <typename T>
void upsample_nearest2x_forward(const T* x, Index N, Index C, Index H, Index W, T* y) {
  for (Index nc = 0; nc < N * C; ++nc) {
    for (Index i = 0; i < 2 * H; ++i)
      for (Index j = 0; j < 2 * W; ++j)
        y[(nc * 2 * H + i) * 2 * W + j] = x[(nc * H + i / 2) * W + j / 2];
  }
}

template <typename T>
void upsample_nearest2x_backward(const T* dy, Index N, Index C, Index H, Index W, T* dx) {
  for (Index nc = 0; nc < N * C; ++nc) {
    for (Index i = 0; i < 2 * H; ++i)
      for (Index j = 0; j < 2 * W; ++j)
        dx[(nc * H + i / 2) * W + j / 2] += dy[(nc * 2 * H + i) * 2 * W + j];
  }
}

#define ERD_CONV_INSTANTIATE(T)                                                                  \
  template void conv2d_forward<T>(const T*, const T*, const T*, const Conv2dShape&, T*, T*);     \
  template void conv2d_backward<T>(const T*, const T*, const T*, const Conv2dShape&, T*, T*, T*, \
                                   T*);                                                          \
  template void max_pool2_forward<T>(const T*, Index, Index, Index, Index, T*, std::int32_t*);   \
  template void max_pool2_backward<T>(const T*, const std::int32_t*, Index, Index, Index, Index, \
                                      T*);                                                       \
  template void upsample_nearest2x_forward<T>(const T*, Index, Index, Index, Index, T*);         \
  template void upsample_nearest2x_backward<T>(const T*, Index, Index, Index, Index, T*);
ERD_CONV_INSTANTIATE(float)
ERD_CONV_INSTANTIATE(double)
#undef ERD_CONV_INSTANTIATE

}  // namespace erd::nn
