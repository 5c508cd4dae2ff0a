// bench_erd: erd's ERD and LSTM-3LR against PyTorch on this CPU, same shapes, same thread
// count, in one invocation: a full training step (batch 16, 100 steps, 54 dims, SGD with
// clipping) and a batch-1 generation step. Prints both sides, the ratio, the achieved
// GFLOP/s and the fraction of the peak measured here (2048^3) in the step's precision, and
// peak memory. Our training step runs in F32 on oneDNN's sgemm (the default), on OpenBLAS's
// (ERD_SGEMM=openblas, the BLAS PyTorch uses) and in BF16 (--precision bf16); PyTorch's in F32
// and under its own BF16 autocast. Every erd row is put beside both PyTorch ones.
//
//   build/bench/bench_erd [--steps 5] [--threads 2] [--python /usr/bin/python3]
#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>

#include "erd/core/parallel.h"
#include "erd/nn/gemm.h"
#include "erd/train/benchmark.h"

#include "bench/bench_util.h"

namespace {

using erd::bench::arg;
using erd::bench::sgemm_peak_gflops;

struct SideResult {
  double train_s = 0, gen_ms = 0;
  long max_rss_kb = 0;
  std::string version;
};

// Runs one side in its own process under /usr/bin/time, so each peak RSS is its own.
SideResult run_side(const std::string& command) {
  const std::string cmd = "/usr/bin/time -f 'max_rss_kb=%M' " + command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  SideResult r;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) {
    std::sscanf(line, "train_step_s=%lf", &r.train_s);
    std::sscanf(line, "gen_step_ms=%lf", &r.gen_ms);
    std::sscanf(line, "max_rss_kb=%ld", &r.max_rss_kb);
    if (std::string(line).rfind("torch=", 0) == 0)
      r.version = std::string(line).substr(6, std::string(line).find(' ') - 6);
    std::sscanf(line, "gen_step_ms=%lf", &r.gen_ms);
  }
  if (::pclose(pipe) != 0 || r.train_s == 0) throw std::runtime_error("failed: " + cmd);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int steps = std::stoi(arg(argc, argv, "--steps", "5"));
    const int threads = std::stoi(arg(argc, argv, "--threads", "2"));
    const std::string python = arg(argc, argv, "--python", "/usr/bin/python3");
    erd::core::set_threads(threads);
    erd::nn::set_gemm_threads(threads);
    const double peak = sgemm_peak_gflops();
    const double peak_bf16 = erd::bench::bf16_peak_gflops();
    std::printf(
        "bench_erd: batch 16, 100 steps, 54 dims, %d timed steps (median), %d threads, %s build\n",
        steps, threads, ERD_BUILD_TYPE);
    std::printf(
        "GEMM 2048^3 peak measured here (nn::gemm, oneDNN): F32 %.1f GFLOP/s, BF16 %.1f "
        "GFLOP/s%s\n",
        peak, peak_bf16, peak_bf16 > 0 ? "" : " (no BF16 units: the bf16 rows run F32)");
    std::printf("%-9s %-17s %10s %10s %7s %10s %7s %9s %7s\n", "model", "case", "erd", "PyTorch",
                "ratio", "PyTorch", "ratio", "GFLOP/s", "% peak");
    std::printf("%-9s %-17s %10s %10s %7s %10s %7s\n", "", "", "", "F32", "", "BF16", "");
    for (const std::string model : {"erd", "lstm3lr"}) {
      const auto config = model == "erd" ? erd::models::erd_paper_config(54)
                                         : erd::models::lstm3lr_paper_config(54);
      const double gflop = 3.0 * erd::train::forward_flops(config, 16 * 100) / 1e9;
      auto ours_command = [&](const char* precision) {
        return std::string(ERD_BINARY) + " --threads " + std::to_string(threads) + " --precision " +
               precision + " bench --model " + model + " --batch 16 --seq 100 --steps " +
               std::to_string(steps);
      };
      auto torch_command = [&](const char* precision) {
        return python + " " + ERD_BENCH_DIR + "/torch_erd.py " + model + " 16 100 " +
               std::to_string(steps) + " " + std::to_string(threads) + " " + precision;
      };
      const SideResult ours = run_side(ours_command("f32"));
      // The same on OpenBLAS's sgemm, the BLAS PyTorch's products run on: what the core is
      // worth without the faster BLAS.
      const SideResult ours_openblas = run_side("env ERD_SGEMM=openblas " + ours_command("f32"));
      const SideResult ours_bf16 = run_side(ours_command("bf16"));
      const SideResult torch = run_side(torch_command("f32"));
      const SideResult torch_bf16 = run_side(torch_command("bf16"));
      struct Row {
        const char* what;
        const SideResult* side;
        double peak;
      };
      for (const Row& r :
           {Row{"train step F32", &ours, peak}, Row{"  (OpenBLAS)", &ours_openblas, peak},
            Row{"train step BF16", &ours_bf16, peak_bf16}}) {
        const double gflops = gflop / r.side->train_s;
        std::printf("%-9s %-17s %9.3fs %9.3fs %6.2fx %9.3fs %6.2fx %9.1f %6.1f%%\n", model.c_str(),
                    r.what, r.side->train_s, torch.train_s, torch.train_s / r.side->train_s,
                    torch_bf16.train_s, torch_bf16.train_s / r.side->train_s, gflops,
                    r.peak > 0 ? 100.0 * gflops / r.peak : 0.0);
      }
      for (const Row& r : {Row{"gen step F32", &ours, 0}, Row{"gen step BF16", &ours_bf16, 0}}) {
        std::printf("%-9s %-17s %8.3fms %8.3fms %6.2fx %8.3fms %6.2fx\n", model.c_str(), r.what,
                    r.side->gen_ms, torch.gen_ms, torch.gen_ms / r.side->gen_ms, torch_bf16.gen_ms,
                    torch_bf16.gen_ms / r.side->gen_ms);
      }
      std::printf("%-9s %-17s %8.0fMB %8.0fMB %6.2fx   (process peak RSS, F32; PyTorch %s)\n",
                  model.c_str(), "peak memory", ours.max_rss_kb / 1024.0, torch.max_rss_kb / 1024.0,
                  static_cast<double>(torch.max_rss_kb) / static_cast<double>(ours.max_rss_kb),
                  torch.version.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_erd: %s\n", e.what());
    return 1;
  }
}
