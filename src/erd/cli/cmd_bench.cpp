#include "erd/cli/cmd_bench.h"

#include <cstdio>
#include <string>

#include "erd/core/parallel.h"
#include "erd/nn/precision.h"
#include "erd/train/benchmark.h"

namespace erd::cli {

CLI::App* add_bench(CLI::App& app, BenchFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time a training step and a generation step of the paper's ERD or LSTM-3LR");
  cmd->add_option("--model", f.model, "erd or lstm3lr")
      ->check(CLI::IsMember({"erd", "lstm3lr"}))
      ->capture_default_str();
  cmd->add_option("--batch", f.batch, "Sequences per training step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seq", f.seq, "Time steps per sequence")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--steps", f.steps, "Timed training steps (after one warm-up)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return cmd;
}

int run_bench(const BenchFlags& f) {
  const auto config =
      f.model == "erd" ? models::erd_paper_config(54) : models::lstm3lr_paper_config(54);
  const train::BenchResult r = train::benchmark_model(config, f.batch, f.seq, f.steps);
  std::printf("model=%s batch=%lld seq=%lld threads=%d params=%td precision=%s\n", f.model.c_str(),
              f.batch, f.seq, core::threads(), models::ErdModel(config).params().size(),
              std::string(nn::precision_name(nn::precision())).c_str());
  std::printf("train_gflop=%.3f train_gflops=%.1f\n", r.train_gflop,
              r.train_gflop / r.train_step_s);
  std::printf("train_step_s=%.6f\n", r.train_step_s);
  std::printf("gen_step_ms=%.6f\n", r.gen_step_ms);
  return 0;
}

}  // namespace erd::cli
