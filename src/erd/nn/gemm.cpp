#include "erd/nn/gemm.h"

#include <cblas.h>
#include <dnnl.h>

#include <cstdlib>
#include <limits>
#include <string_view>
#include <vector>

#include "erd/core/error.h"
#include "erd/nn/blas_threads.h"
#include "erd/nn/gemm_bf16.h"
#include "erd/nn/gemm_small.h"
#include "erd/nn/precision.h"

extern "C" void omp_set_num_threads(int n);  // libgomp, the runtime Debian's oneDNN is built on

namespace erd::nn {
namespace {

// BLAS takes int; sizes are checked once here instead of at every call site.
int blas_int(Index v, const char* what) {
  ERD_CHECK(v >= 0 && v <= std::numeric_limits<int>::max(), ErrorKind::kShape, "gemm: ", what,
            " = ", v, " does not fit a BLAS int");
  return static_cast<int>(v);
}

enum class SgemmBackend { kOneDnn, kOpenBlas };

// ERD_SGEMM=openblas runs the float products on OpenBLAS's sgemm, the one PyTorch's CPU
// matrix products use, so a benchmark can show what the BLAS alone is worth (bench_erd).
SgemmBackend sgemm_backend() {
  static const SgemmBackend backend = [] {
    const char* v = std::getenv("ERD_SGEMM");
    if (v == nullptr || std::string_view(v).empty() || std::string_view(v) == "onednn") {
      return SgemmBackend::kOneDnn;
    }
    ERD_CHECK(std::string_view(v) == "openblas", ErrorKind::kInvalidArgument,
              "environment variable ERD_SGEMM = '", v,
              "': expected onednn (the default) or openblas");
    return SgemmBackend::kOpenBlas;
  }();
  return backend;
}

void check_dnnl(dnnl_status_t status) {
  ERD_CHECK(status == dnnl_success, ErrorKind::kInternal, "gemm: oneDNN's sgemm failed (status ",
            static_cast<int>(status), ")");
}

}  // namespace

template <>
void gemm<float>(bool trans_a, bool trans_b, Index M, Index N, Index K, float alpha, const float* A,
                 Index lda, const float* B, Index ldb, float beta, float* C, Index ldc) {
  if (M == 0 || N == 0) return;
  if (K > 0 && precision() == Precision::kBf16) {
    detail::gemm_bf16(trans_a, trans_b, M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
    return;
  }
  if (M == 1 && K > 0) {
    // One row (generation at batch 1): a matrix-vector product, bound by reading B once.
    // OpenBLAS's sgemv streams B at close to memory bandwidth; its sgemm does not for M = 1.
    const int inc_a = trans_a ? blas_int(lda, "lda") : 1;
    if (trans_b) {  // C = A B^T with B [N, K]: y = B a
      cblas_sgemv(CblasRowMajor, CblasNoTrans, blas_int(N, "N"), blas_int(K, "K"), alpha, B,
                  blas_int(ldb, "ldb"), A, inc_a, beta, C, 1);
    } else {  // C = A B with B [K, N]: y = B^T a
      cblas_sgemv(CblasRowMajor, CblasTrans, blas_int(K, "K"), blas_int(N, "N"), alpha, B,
                  blas_int(ldb, "ldb"), A, inc_a, beta, C, 1);
    }
    return;
  }
  // oneDNN's sgemm by default, not OpenBLAS's: Debian's OpenBLAS 0.3.21 does not know Zen 5 and
  // runs its Cooperlake kernels there, at about half of oneDNN's speed on every shape the
  // networks use (bench_gemm).
  if (sgemm_backend() == SgemmBackend::kOpenBlas) {
    cblas_sgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans,
                trans_b ? CblasTrans : CblasNoTrans, blas_int(M, "M"), blas_int(N, "N"),
                blas_int(K, "K"), alpha, A, blas_int(lda, "lda"), B, blas_int(ldb, "ldb"), beta, C,
                blas_int(ldc, "ldc"));
    return;
  }
  if (K == 0) {  // an empty sum: C = beta C, which oneDNN's sgemm skips (it leaves C as it was)
    for (Index i = 0; i < M; ++i) {
      float* c = C + i * ldc;
      for (Index j = 0; j < N; ++j) c[j] = beta == 0.0f ? 0.0f : beta * c[j];
    }
    return;
  }
  if (detail::gemm_small_applies(trans_a, trans_b, M, N, K)) {  // the all-MLP's temporal layers
    detail::gemm_small(trans_a, trans_b, M, N, K, alpha, A, lda, B, ldb, beta, C, ldc);
    return;
  }
  if (!trans_a && trans_b && M >= 16 && M <= 128 && N >= 2048) {
    // A few rows times a wide B^T (an LSTM's recurrent step, B = 32 and 4 H = 4000): oneDNN's
    // kernel for this shape runs at a third of its speed, the transposed product
    // C^T = B A^T at full speed; the transpose back costs M N of the 2 M N K.
    thread_local std::vector<float> ct;
    ct.resize(static_cast<std::size_t>(M * N));
    check_dnnl(dnnl_sgemm('N', 'T', N, M, K, alpha, B, ldb, A, lda, 0.0f, ct.data(), M));
    for (Index i = 0; i < M; ++i) {
      float* c = C + i * ldc;
      if (beta == 0.0f) {
        for (Index j = 0; j < N; ++j) c[j] = ct[static_cast<std::size_t>(j * M + i)];
      } else {
        for (Index j = 0; j < N; ++j) c[j] = beta * c[j] + ct[static_cast<std::size_t>(j * M + i)];
      }
    }
    return;
  }
  check_dnnl(dnnl_sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', M, N, K, alpha, A, lda, B, ldb,
                        beta, C, ldc));
}

template <>
void gemm<double>(bool trans_a, bool trans_b, Index M, Index N, Index K, double alpha,
                  const double* A, Index lda, const double* B, Index ldb, double beta, double* C,
                  Index ldc) {
  if (M == 0 || N == 0) return;
  const OneBlasThread one;
  cblas_dgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans,
              trans_b ? CblasTrans : CblasNoTrans, blas_int(M, "M"), blas_int(N, "N"),
              blas_int(K, "K"), alpha, A, blas_int(lda, "lda"), B, blas_int(ldb, "ldb"), beta, C,
              blas_int(ldc, "ldc"));
}

template <typename T>
void gemm_reference(bool trans_a, bool trans_b, Index M, Index N, Index K, T alpha, const T* A,
                    Index lda, const T* B, Index ldb, T beta, T* C, Index ldc) {
  for (Index i = 0; i < M; ++i) {
    for (Index j = 0; j < N; ++j) {
      double s = 0.0;
      for (Index k = 0; k < K; ++k) {
        const T a = trans_a ? A[k * lda + i] : A[i * lda + k];
        const T b = trans_b ? B[j * ldb + k] : B[k * ldb + j];
        s += static_cast<double>(a) * static_cast<double>(b);
      }
      // beta == 0 overwrites, as BLAS does, so uninitialised C (even NaN) is fine.
      C[i * ldc + j] = static_cast<T>(alpha * s + (beta == T(0) ? 0.0 : beta * C[i * ldc + j]));
    }
  }
}

template void gemm_reference<float>(bool, bool, Index, Index, Index, float, const float*, Index,
                                    const float*, Index, float, float*, Index);
template void gemm_reference<double>(bool, bool, Index, Index, Index, double, const double*, Index,
                                     const double*, Index, double, double*, Index);

void set_gemm_threads(int n) {
  openblas_set_num_threads(n);  // float matrix-vector products (double runs on one, blas_threads.h)
  omp_set_num_threads(n);       // oneDNN's sgemm
}

}  // namespace erd::nn
