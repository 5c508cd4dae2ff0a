// File: bench/bench_util.h
//
// What every benchmark program needs: its `--name value` flags, the median of timed runs, and
// the machine's SGEMM peak (the yardstick for "fraction of peak": nn::gemm on a 2048^3
// product, best of 4, on the threads already set with nn::set_gemm_threads).
#pragma once

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "erd/nn/gemm.h"

namespace erd::bench {

inline std::string arg(int argc, char** argv, const std::string& name, const std::string& def) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == name) return argv[i + 1];
  }
  return def;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

inline double sgemm_peak_gflops() {
  const Index n = 2048;
  std::vector<float> a(n * n, 1.0f), b(n * n, 0.5f), c(n * n);
  double best = 0;
  for (int r = 0; r < 4; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    nn::gemm<float>(false, false, n, n, n, 1.0f, a.data(), n, b.data(), n, 0.0f, c.data(), n);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 2.0 * n * n * n / s / 1e9);
  }
  return best;
}

}  // namespace erd::bench
