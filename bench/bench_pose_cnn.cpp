// bench_pose_cnn: erd's two-scale per-frame detector (models/pose_cnn.h: 128 and 64 pixel
// crops, 5 conv layers each, 12 x 12 maps of 14 joints) against the same network in PyTorch
// (bench/torch_pose_cnn.py), same thread count, in one invocation: a training step (forward,
// Euclidean loss, backward, Adam) at batch 16 and batch-16 inference, as images per second.
// Both precisions in the same run: F32, and BF16 (the convolutions' inputs in BF16, F32
// accumulation, docs/spec/precision.md) beside PyTorch under torch.autocast BF16. Prints both
// sides, the ratios, erd's GFLOP/s and their fraction of the GEMM peak of the same precision
// measured on the same threads (the convolutions run on oneDNN's direct kernels, not on that
// GEMM, so this is a yardstick). BF16 rows are left out, with a line, on a CPU without BF16.
//
//   build/bench/bench_pose_cnn [--steps 10] [--threads 1] [--python /usr/bin/python3]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "erd/core/parallel.h"
#include "erd/core/rng.h"
#include "erd/models/pose_cnn.h"
#include "erd/nn/conv.h"
#include "erd/nn/gemm.h"
#include "erd/nn/optim.h"
#include "erd/nn/precision.h"

#include "bench/bench_util.h"

namespace {

using erd::bench::arg;
using erd::bench::bf16_peak_gflops;
using erd::bench::median;
using erd::bench::sgemm_peak_gflops;

// Multiply-adds of one forward pass of one scale (2 FLOPs each).
double forward_macs(const erd::models::PoseCnnConfig& c) {
  const double S = static_cast<double>(c.input);
  const auto& ch = c.channels;
  double m = 0;
  m += (S / 2) * (S / 2) * ch[0] * 3 * 25;
  m += (S / 4) * (S / 4) * ch[1] * ch[0] * 25;
  m += (S / 8) * (S / 8) * (ch[2] * ch[1] + ch[3] * ch[2] + ch[4] * ch[3]) * 9;
  const double g = static_cast<double>(c.grid());
  m += g * g * static_cast<double>(c.joints * ch[4] * c.head_kernel * c.head_kernel);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int steps = std::stoi(arg(argc, argv, "--steps", "10"));
    const int threads = std::stoi(arg(argc, argv, "--threads", "1"));
    const std::string python = arg(argc, argv, "--python", "/usr/bin/python3");
    const erd::Index B = 16;
    erd::core::set_threads(threads);
    erd::nn::set_gemm_threads(threads);
    erd::nn::set_conv_threads(threads);
    erd::models::TwoScalePoseCnn net;
    erd::Rng rng(1);
    net.init(rng);
    std::vector<float> fine(B * 3 * 128 * 128), coarse(B * 3 * 64 * 64), target(B * 14 * 144);
    for (auto& v : fine) v = static_cast<float>(rng.uniform() - 0.5);
    for (auto& v : coarse) v = static_cast<float>(rng.uniform() - 0.5);
    for (auto& v : target) v = static_cast<float>(rng.uniform());
    const double fwd = 2.0 * static_cast<double>(B) *
                       (forward_macs(net.fine().config()) + forward_macs(net.coarse().config()));
    // The median seconds of a training step and of an inference pass, ours and PyTorch's.
    struct Times {
      double train = 0, infer = 0;
    };
    const auto ours = [&] {
      erd::nn::Adam adam;
      auto step = [&] {
        net.params().zero_grads();
        net.forward(fine.data(), coarse.data(), B);
        net.loss(target.data());
        net.backward();
        adam.step(net.params().params(), net.params().grads(), 1e-3);
      };
      for (int i = 0; i < 2; ++i) step();
      std::vector<double> train, infer;
      for (int i = 0; i < steps; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        step();
        train.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        t0 = std::chrono::steady_clock::now();
        net.forward(fine.data(), coarse.data(), B);
        infer.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      return Times{median(train), median(infer)};
    };
    std::string version;
    const auto torch = [&](const char* precision) {
      Times t;
      const std::string cmd = python + " " + ERD_BENCH_DIR + "/torch_pose_cnn.py " +
                              std::to_string(B) + " " + std::to_string(steps) + " " +
                              std::to_string(threads) + " " + precision + " 2>&1";
      FILE* pipe = ::popen(cmd.c_str(), "r");
      char line[512];
      while (std::fgets(line, sizeof line, pipe)) {
        std::sscanf(line, "train_step_s=%lf", &t.train);
        std::sscanf(line, "infer_s=%lf", &t.infer);
        if (std::string(line).rfind("torch=", 0) == 0)
          version = std::string(line).substr(6, std::string(line).find('\n') - 6);
      }
      if (::pclose(pipe) != 0 || t.train == 0) throw std::runtime_error("failed: " + cmd);
      return t;
    };
    const Times ours_f32 = ours(), torch_f32 = torch("f32");
    const bool bf16 =
        erd::nn::set_precision(erd::nn::Precision::kBf16) == erd::nn::Precision::kBf16;
    const Times ours_bf16 = bf16 ? ours() : Times{}, torch_bf16 = bf16 ? torch("bf16") : Times{};
    erd::nn::set_precision(erd::nn::Precision::kF32);
    std::printf(
        "bench_pose_cnn: %lld parameters, batch %lld, %d timed steps (median), %d threads, "
        "%s build, PyTorch %s\n",
        static_cast<long long>(net.params().size()), static_cast<long long>(B), steps, threads,
        ERD_BUILD_TYPE, version.c_str());
    const double peak = sgemm_peak_gflops(), peak_bf16 = bf16 ? bf16_peak_gflops() : 0.0;
    std::printf("GEMM 2048^3 peak measured here: F32 %.1f GFLOP/s, BF16 %.1f GFLOP/s\n", peak,
                peak_bf16);
    std::printf("%-26s %14s %14s %8s\n", "case", "PyTorch", "erd", "x PyTorch");
    const auto row = [&](const char* name, double flops, double torch_s, double ours_s,
                         double of_peak) {
      const double gflops = flops / ours_s / 1e9;
      std::printf(
          "%-26s %10.1f im/s %10.1f im/s %7.2fx   (erd %.1f GFLOP/s, %.0f %% of the peak)\n", name,
          B / torch_s, B / ours_s, torch_s / ours_s, gflops, 100.0 * gflops / of_peak);
    };
    row("training step, F32", 3.0 * fwd, torch_f32.train, ours_f32.train, peak);
    row("inference, F32", fwd, torch_f32.infer, ours_f32.infer, peak);
    if (bf16) {
      row("training step, BF16", 3.0 * fwd, torch_bf16.train, ours_bf16.train, peak_bf16);
      row("inference, BF16", fwd, torch_bf16.infer, ours_bf16.infer, peak_bf16);
      std::printf(
          "erd BF16 against erd F32: training step %.2fx, inference %.2fx; erd BF16 "
          "against PyTorch F32: %.2fx, %.2fx\n",
          ours_f32.train / ours_bf16.train, ours_f32.infer / ours_bf16.infer,
          torch_f32.train / ours_bf16.train, torch_f32.infer / ours_bf16.infer);
    } else {
      std::printf("BF16: this CPU has no AVX-512 BF16 instructions; no BF16 rows\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pose_cnn: %s\n", e.what());
    return 1;
  }
}
