// File: cli/cmd_bench.h
//
// `erd bench`: times our side alone (a training step and a batch-1 generation step of
// the paper's ERD or LSTM-3LR) and ends with the lines `train_step_s=<median seconds>` and
// `gen_step_ms=<median milliseconds>`, a stable form for scripts. bench/bench_erd runs
// it beside PyTorch.
#pragma once

#include <CLI/CLI.hpp>

namespace erd::cli {

struct BenchFlags {
  std::string model = "erd";
  long long batch = 16;
  long long seq = 100;
  int steps = 5;
};

CLI::App* add_bench(CLI::App& app, BenchFlags& flags);
int run_bench(const BenchFlags& flags);

}  // namespace erd::cli
