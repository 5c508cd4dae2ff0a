// File: nn/omp_blocks.h
//
// Our own loops on the OpenMP threads oneDNN already runs on (libgomp, sized by
// set_gemm_threads): the BF16 conversions and the batch-1 BF16 product (nn/gemm_bf16.cpp)
// would otherwise run on one of the two cores while the other waits. libgomp's entry point is
// called directly instead of through `#pragma omp`, because the fuzzing build compiles with
// Clang, whose OpenMP lowering targets another runtime (libomp) than the one linked here.
//
//   omp_blocks(rows, 256, [&](Index begin, Index end) { for (r = begin..end) ...; });
#pragma once

#include <algorithm>

#include "erd/core/types.h"

extern "C" {
void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags);
int omp_get_thread_num(void);
int omp_get_num_threads(void);
int omp_get_max_threads(void);
}

namespace erd::nn {

// Runs fn(begin, end) over contiguous blocks that cover [0, n), one block per thread; on one
// thread when n is below 2 * min_per_thread. Each item belongs to exactly one block, so the
// results do not depend on the thread count.
template <typename Fn>
void omp_blocks(Index n, Index min_per_thread, const Fn& fn) {
  const Index threads = std::min<Index>(omp_get_max_threads(),
                                        std::max<Index>(1, n / std::max<Index>(1, min_per_thread)));
  if (threads <= 1) {
    if (n > 0) fn(Index{0}, n);
    return;
  }
  struct Job {
    const Fn* fn;
    Index n;
  } job{&fn, n};
  GOMP_parallel(
      [](void* data) {
        const Job& j = *static_cast<const Job*>(data);
        const Index t = omp_get_thread_num(), nt = omp_get_num_threads();
        const Index begin = j.n * t / nt, end = j.n * (t + 1) / nt;
        if (begin < end) (*j.fn)(begin, end);
      },
      &job, static_cast<unsigned>(threads), 0);
}

}  // namespace erd::nn
