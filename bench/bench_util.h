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
#include "erd/nn/precision.h"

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

// The best of 4 products 2048^3 through nn::gemm in the process's precision (nn/precision.h).
// Under BF16 both operands lie in one Bf16Weights scope, converted once before the timing, as
// a training step's weights are: the peak of the products, not of the conversions.
inline double gemm_peak_gflops() {
  const Index n = 2048;
  std::vector<float> ab(2 * n * n, 1.0f), c(n * n);
  std::fill(ab.begin() + n * n, ab.end(), 0.5f);
  const float* a = ab.data();
  const float* b = ab.data() + n * n;
  const nn::Bf16Weights scope(ab);
  nn::gemm<float>(false, false, n, n, n, 1.0f, a, n, b, n, 0.0f, c.data(), n);  // converts
  double best = 0;
  for (int r = 0; r < 4; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    nn::gemm<float>(false, false, n, n, n, 1.0f, a, n, b, n, 0.0f, c.data(), n);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 2.0 * n * n * n / s / 1e9);
  }
  return best;
}

// The F32 peak whatever the process's precision.
inline double sgemm_peak_gflops() {
  const nn::Precision was = nn::precision();
  nn::set_precision(nn::Precision::kF32);
  const double peak = gemm_peak_gflops();
  nn::set_precision(was);
  return peak;
}

// The BF16 peak (BF16 inputs, F32 accumulation), 0 on a CPU without BF16 units.
inline double bf16_peak_gflops() {
  const nn::Precision was = nn::precision();
  if (nn::set_precision(nn::Precision::kBf16) != nn::Precision::kBf16) return 0.0;
  const double peak = gemm_peak_gflops();
  nn::set_precision(was);
  return peak;
}

}  // namespace erd::bench
