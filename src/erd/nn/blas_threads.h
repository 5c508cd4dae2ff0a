// File: nn/blas_threads.h
//
// OpenBLAS picks its double-precision kernels and blocking by the thread count (its parallel
// potrf blocks by it; its dgemm takes another path for small products on one thread), so the
// last bits of a double result, and the GPDM's SCG search after them, changed with
// `--threads` (0.01 in the GPDM's Table 1 row). The double routines run on one BLAS thread
// under this guard, so no result depends on --threads (docs/cli.md promises it). Float
// products are bit-identical across thread counts as they are (tested) and keep the threads.
//
//   { const nn::OneBlasThread one; cblas_dgemm(...); }
#pragma once

extern "C" {
int openblas_get_num_threads(void);
void openblas_set_num_threads(int n);
}

namespace erd::nn {

class OneBlasThread {
 public:
  OneBlasThread() : saved_(openblas_get_num_threads()) {
    if (saved_ != 1) openblas_set_num_threads(1);
  }
  ~OneBlasThread() {
    if (saved_ != 1) openblas_set_num_threads(saved_);
  }
  OneBlasThread(const OneBlasThread&) = delete;
  OneBlasThread& operator=(const OneBlasThread&) = delete;

 private:
  int saved_;
};

}  // namespace erd::nn
