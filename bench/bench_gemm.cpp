// bench_gemm: nn::gemm (float: oneDNN's sgemm) against OpenBLAS's sgemm called directly, on
// the matrix products one training iteration of the ERD and the LSTM-3LR runs (batch 32,
// 150 steps: rows = 4800 for the whole sequence, 32 for one recurrent step), in one run on
// the same threads. Prints GFLOP/s of both, the ratio and the fraction of the 2048^3 peak.
//
//   build/bench/bench_gemm [--threads 2] [--seconds 0.3]
#include <cblas.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "erd/core/parallel.h"
#include "erd/nn/gemm.h"

#include "bench/bench_util.h"

namespace {

using erd::Index;

struct Shape {
  const char* what;
  bool trans_a, trans_b;
  Index M, N, K;
};

// Best of 3 rounds, each repeating the product for at least `seconds`.
template <typename F>
double seconds_per_call(F&& f, double seconds) {
  double best = 1e30;
  for (int round = 0; round < 3; ++round) {
    int calls = 0;
    double elapsed = 0;
    const auto t0 = std::chrono::steady_clock::now();
    do {
      f();
      ++calls;
      elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (elapsed < seconds);
    best = std::min(best, elapsed / calls);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = std::stoi(erd::bench::arg(argc, argv, "--threads", "2"));
  const double seconds = std::stod(erd::bench::arg(argc, argv, "--seconds", "0.3"));
  erd::core::set_threads(threads);
  erd::nn::set_gemm_threads(threads);
  const double peak = erd::bench::sgemm_peak_gflops();
  const Shape shapes[] = {
      {"LSTM input, all steps", false, true, 4800, 4000, 1000},
      {"LSTM recurrent step", false, true, 32, 4000, 1000},
      {"LSTM dh, one step", false, false, 32, 1000, 4000},
      {"LSTM dW_hh", true, false, 4000, 1000, 4768},
      {"LSTM dx", false, false, 4800, 1000, 4000},
      {"encoder 500 -> 500", false, true, 4800, 500, 500},
      {"encoder dW", true, false, 500, 500, 4800},
      {"decoder 100 -> 54", false, true, 4800, 54, 100},
      {"square 2048", false, false, 2048, 2048, 2048},
  };
  std::printf("bench_gemm: %d threads, %s build; peak (nn::gemm 2048^3) %.1f GFLOP/s\n", threads,
              ERD_BUILD_TYPE, peak);
  std::printf("%-22s %2s %5s %5s %5s %10s %10s %7s %7s\n", "product", "op", "M", "N", "K",
              "OpenBLAS", "erd", "ratio", "% peak");
  std::mt19937 gen(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const Shape& s : shapes) {
    std::vector<float> a(static_cast<std::size_t>(s.M * s.K)),
        b(static_cast<std::size_t>(s.K * s.N)), c(static_cast<std::size_t>(s.M * s.N));
    for (float& v : a) v = u(gen);
    for (float& v : b) v = u(gen);
    const Index lda = s.trans_a ? s.M : s.K, ldb = s.trans_b ? s.K : s.N;
    const double openblas = seconds_per_call(
        [&] {
          cblas_sgemm(CblasRowMajor, s.trans_a ? CblasTrans : CblasNoTrans,
                      s.trans_b ? CblasTrans : CblasNoTrans, static_cast<int>(s.M),
                      static_cast<int>(s.N), static_cast<int>(s.K), 1.0f, a.data(),
                      static_cast<int>(lda), b.data(), static_cast<int>(ldb), 1.0f, c.data(),
                      static_cast<int>(s.N));
        },
        seconds);
    const double ours = seconds_per_call(
        [&] {
          erd::nn::gemm<float>(s.trans_a, s.trans_b, s.M, s.N, s.K, 1.0f, a.data(), lda, b.data(),
                               ldb, 1.0f, c.data(), s.N);
        },
        seconds);
    const double gflop = 2.0 * s.M * s.N * s.K / 1e9;
    const std::string op = std::string(s.trans_a ? "T" : "N") + (s.trans_b ? "T" : "N");
    std::printf("%-22s %2s %5ld %5ld %5ld %10.1f %10.1f %6.2fx %6.1f%%\n", s.what, op.c_str(),
                static_cast<long>(s.M), static_cast<long>(s.N), static_cast<long>(s.K),
                gflop / openblas, gflop / ours, openblas / ours, 100.0 * gflop / ours / peak);
  }
  return 0;
}
