#include "erd/nn/cholesky.h"

#include <cblas.h>

#include <cmath>
#include <limits>

#include "erd/core/error.h"
#include "erd/nn/blas_threads.h"

// LAPACK's Fortran entry points as OpenBLAS exports them (Debian ships no LAPACKE header
// for OpenBLAS; these two signatures are all we need).
extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info);
}

namespace erd::nn {
namespace {

int lapack_int(Index v) {
  ERD_CHECK(v >= 0 && v <= std::numeric_limits<int>::max(), ErrorKind::kShape, "cholesky: n = ", v,
            " does not fit a LAPACK int");
  return static_cast<int>(v);
}

// A row-major lower triangle read by column-major LAPACK is the upper triangle of the
// transpose, which for a symmetric matrix is the same matrix: so every call passes 'U'
// and the row-major lower triangle holds the result.
constexpr char kUpper = 'U';

}  // namespace

Cholesky cholesky(std::span<const double> K, Index n, std::string_view what) {
  Cholesky c;
  c.factor(K, n, what);
  return c;
}

void Cholesky::factor(std::span<const double> K, Index n, std::string_view what) {
  ERD_CHECK(static_cast<Index>(K.size()) == n * n, ErrorKind::kShape, "cholesky(", what,
            "): ", K.size(), " values, expected ", n, "*", n);
  const int ni = lapack_int(n);
  double mean_diag = 0.0;
  for (Index i = 0; i < n; ++i) mean_diag += K[static_cast<std::size_t>(i * n + i)];
  mean_diag = n > 0 ? mean_diag / static_cast<double>(n) : 0.0;
  ERD_CHECK(std::isfinite(mean_diag), ErrorKind::kNumeric, "cholesky(", what,
            "): the matrix has a non-finite diagonal");
  n_ = n;
  double jitter = 0.0;
  for (int attempt = 0; attempt <= 5; ++attempt) {
    factor_.assign(K.begin(), K.end());
    for (Index i = 0; i < n; ++i) factor_[static_cast<std::size_t>(i * n + i)] += jitter;
    int info = 0;
    {
      const OneBlasThread one;
      dpotrf_(&kUpper, &ni, factor_.data(), &ni, &info);
    }
    ERD_CHECK(info >= 0, ErrorKind::kInternal, "cholesky(", what, "): dpotrf argument ", -info,
              " is invalid");
    if (info == 0) {
      for (Index i = 0; i < n; ++i)
        for (Index j = i + 1; j < n; ++j) factor_[static_cast<std::size_t>(i * n + j)] = 0.0;
      jitter_ = jitter;
      return;
    }
    jitter = jitter == 0.0 ? 1e-8 * mean_diag : jitter * 10.0;
  }
  throw Error(ErrorKind::kNumeric, "cholesky(" + std::string(what) + "): the " + std::to_string(n) +
                                       "x" + std::to_string(n) +
                                       " matrix is not positive definite, even with diagonal "
                                       "jitter up to 1e-3 * mean(diag)");
}

double Cholesky::log_det() const {
  double s = 0.0;
  for (Index i = 0; i < n_; ++i) s += std::log(factor_[static_cast<std::size_t>(i * n_ + i)]);
  return 2.0 * s;
}

void Cholesky::solve(std::span<double> b, Index n_rhs) const {
  ERD_CHECK(static_cast<Index>(b.size()) == n_ * n_rhs, ErrorKind::kShape,
            "Cholesky::solve: ", b.size(), " values, expected ", n_, "*", n_rhs);
  if (n_ == 0 || n_rhs == 0) return;
  const int ni = lapack_int(n_), ri = lapack_int(n_rhs);
  // K^-1 b = L^-T (L^-1 b).
  const OneBlasThread one;
  cblas_dtrsm(CblasRowMajor, CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, ni, ri, 1.0,
              factor_.data(), ni, b.data(), ri);
  cblas_dtrsm(CblasRowMajor, CblasLeft, CblasLower, CblasTrans, CblasNonUnit, ni, ri, 1.0,
              factor_.data(), ni, b.data(), ri);
}

void Cholesky::inverse(std::vector<double>& inv) const {
  inv.assign(factor_.begin(), factor_.end());
  const int ni = lapack_int(n_);
  int info = 0;
  if (n_ > 0) {
    const OneBlasThread one;
    dpotri_(&kUpper, &ni, inv.data(), &ni, &info);
  }
  ERD_CHECK(info == 0, ErrorKind::kNumeric, "Cholesky::inverse: dpotri returned ", info);
  for (Index i = 0; i < n_; ++i)
    for (Index j = i + 1; j < n_; ++j)
      inv[static_cast<std::size_t>(i * n_ + j)] = inv[static_cast<std::size_t>(j * n_ + i)];
}

}  // namespace erd::nn
