// bench_pose_cnn: erd's two-scale per-frame detector (models/pose_cnn.h: 128 and 64 pixel
// crops, 5 conv layers each, 12 x 12 maps of 14 joints) against the same network in PyTorch
// (bench/torch_pose_cnn.py), same thread count, in one invocation: a training step (forward,
// Euclidean loss, backward, Adam) at batch 16 and batch-16 inference, as images per second.
// Prints both sides, the ratios, erd's GFLOP/s and their fraction of the SGEMM peak measured
// on the same threads (the convolutions run on oneDNN, not on that GEMM, so this is a yardstick).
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

#include "bench/bench_util.h"

namespace {

using erd::bench::arg;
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
      train.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      t0 = std::chrono::steady_clock::now();
      net.forward(fine.data(), coarse.data(), B);
      infer.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    const double ours_train = median(train), ours_infer = median(infer);
    double torch_train = 0, torch_infer = 0;
    std::string version;
    {
      const std::string cmd = python + " " + ERD_BENCH_DIR + "/torch_pose_cnn.py " +
                              std::to_string(B) + " " + std::to_string(steps) + " " +
                              std::to_string(threads) + " 2>&1";
      FILE* pipe = ::popen(cmd.c_str(), "r");
      char line[512];
      while (std::fgets(line, sizeof line, pipe)) {
        std::sscanf(line, "train_step_s=%lf", &torch_train);
        std::sscanf(line, "infer_s=%lf", &torch_infer);
        if (std::string(line).rfind("torch=", 0) == 0)
          version = std::string(line).substr(6, std::string(line).find('\n') - 6);
      }
      if (::pclose(pipe) != 0 || torch_train == 0) throw std::runtime_error("failed: " + cmd);
    }
    const double fwd = 2.0 * static_cast<double>(B) *
                       (forward_macs(net.fine().config()) + forward_macs(net.coarse().config()));
    std::printf(
        "bench_pose_cnn: %lld parameters, batch %lld, %d timed steps (median), %d threads, "
        "%s build, PyTorch %s\n",
        static_cast<long long>(net.params().size()), static_cast<long long>(B), steps, threads,
        ERD_BUILD_TYPE, version.c_str());
    const double peak = sgemm_peak_gflops();
    std::printf("SGEMM 2048^3 peak measured here: %.1f GFLOP/s\n", peak);
    std::printf("%-20s %14s %14s %8s\n", "case", "PyTorch", "erd", "x PyTorch");
    const double train_gflops = 3.0 * fwd / ours_train / 1e9, infer_gflops = fwd / ours_infer / 1e9;
    std::printf(
        "%-20s %10.1f im/s %10.1f im/s %7.2fx   (erd %.1f GFLOP/s, %.0f %% of SGEMM peak)\n",
        "training step", B / torch_train, B / ours_train, torch_train / ours_train, train_gflops,
        100.0 * train_gflops / peak);
    std::printf(
        "%-20s %10.1f im/s %10.1f im/s %7.2fx   (erd %.1f GFLOP/s, %.0f %% of SGEMM peak)\n",
        "inference", B / torch_infer, B / ours_infer, torch_infer / ours_infer, infer_gflops,
        100.0 * infer_gflops / peak);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pose_cnn: %s\n", e.what());
    return 1;
  }
}
