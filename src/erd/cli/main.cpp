// erd: the command-line front end. Only this file catches erd::Error; it prints
// `erd: error: <message>` to stderr and returns the exit code documented in docs/cli.md:
// 0 success, 1 failure during the work, 2 usage error, 3 internal error.
#include <iostream>

#include <CLI/CLI.hpp>

#include "erd/cli/cmd_bench.h"
#include "erd/cli/cmd_dataset.h"
#include "erd/cli/cmd_eval.h"
#include "erd/cli/cmd_export.h"
#include "erd/cli/cmd_generate.h"
#include "erd/cli/cmd_info.h"
#include "erd/cli/cmd_plot.h"
#include "erd/cli/cmd_predict.h"
#include "erd/cli/cmd_render.h"
#include "erd/cli/cmd_score.h"
#include "erd/cli/cmd_train.h"
#include "erd/cli/cmd_video.h"
#include "erd/cli/cmd_video_eval.h"
#include "erd/cli/cmd_video_train.h"
#include "erd/cli/cmd_windows.h"
#include "erd/core/dist.h"
#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/nn/conv.h"
#include "erd/nn/gemm.h"
#include "erd/nn/precision.h"

namespace {

int exit_code(erd::ErrorKind kind) {
  switch (kind) {
    case erd::ErrorKind::kInvalidArgument:
      return 2;
    case erd::ErrorKind::kInternal:
      return 3;
    default:
      return 1;
  }
}

}  // namespace

// NOLINTNEXTLINE(bugprone-exception-escape): outside the catch below only start-up allocations
// can throw, and running out of memory before any work has started may terminate.
int main(int argc, char** argv) {
  // Under mpirun every process runs this; rank 0 alone prints progress and writes files.
  erd::dist::init(&argc, &argv);
  CLI::App app{
      "erd: learning and predicting human motion (Fragkiadaki et al., ICCV 2015, and beyond)"};
  app.set_version_flag("--version", std::string("erd ") + ERD_VERSION);
  app.require_subcommand(1);
  int threads = 0;
  bool quiet = false;
  bool verbose = false;
  app.add_option("--threads", threads, "Worker threads (0: all cores)")->capture_default_str();
  std::string precision = "f32";
  app.add_option("--precision", precision,
                 "Matrix products: f32, or bf16 (BF16 inputs accumulated in F32 on CPUs with "
                 "AVX-512 BF16; weights, gradients and optimiser state stay F32; "
                 "docs/spec/precision.md)")
      ->check(CLI::IsMember({"f32", "bf16"}))
      ->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "No progress on stderr");
  app.add_flag("-v,--verbose", verbose, "On error, also print where in the source it was raised");

  erd::cli::InfoFlags info;
  erd::cli::EvalFlags eval;
  erd::cli::TrainFlags train;
  erd::cli::BenchFlags bench;
  erd::cli::PredictFlags predict;
  erd::cli::GenerateFlags generate;
  erd::cli::ExportFlags export_flags;
  erd::cli::RenderFlags render;
  erd::cli::PlotFlags plot;
  erd::cli::DatasetFlags dataset;
  erd::cli::VideoRenderFlags video_render;
  erd::cli::VideoTrainFlags video_train;
  erd::cli::VideoEvalFlags video_eval;
  erd::cli::WindowsFlags windows;
  erd::cli::ScoreFlags score;
  CLI::App* info_cmd = erd::cli::add_info(app, info);
  CLI::App* eval_cmd = erd::cli::add_eval(app, eval);
  CLI::App* train_cmd = erd::cli::add_train(app, train);
  CLI::App* predict_cmd = erd::cli::add_predict(app, predict);
  CLI::App* generate_cmd = erd::cli::add_generate(app, generate);
  CLI::App* export_cmd = erd::cli::add_export(app, export_flags);
  CLI::App* render_cmd = erd::cli::add_render(app, render);
  CLI::App* plot_cmd = erd::cli::add_plot(app, plot);
  CLI::App* bench_cmd = erd::cli::add_bench(app, bench);
  CLI::App* dataset_cmd = erd::cli::add_dataset(app, dataset);
  CLI::App* video_render_cmd = erd::cli::add_video_render(app, video_render);
  CLI::App* video_train_cmd = erd::cli::add_video_train(app, video_train);
  CLI::App* video_eval_cmd = erd::cli::add_video_eval(app, video_eval);
  CLI::App* windows_cmd = erd::cli::add_windows(app, windows);
  CLI::App* score_cmd = erd::cli::add_score(app, score);
  for (CLI::App* sub :
       {info_cmd, eval_cmd, train_cmd, predict_cmd, generate_cmd, export_cmd, render_cmd, bench_cmd,
        dataset_cmd, video_render_cmd, video_train_cmd, video_eval_cmd, windows_cmd, score_cmd}) {
    sub->fallthrough();
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  erd::cli::set_command_line(argc, argv);
  if (erd::dist::rank() != 0) quiet = true;
  erd::core::set_threads(threads);
  erd::nn::set_gemm_threads(erd::core::threads());
  erd::nn::set_conv_threads(erd::core::threads());
  erd::nn::set_precision(erd::nn::parse_precision(precision));
  try {
    if (*info_cmd) return erd::cli::run_info(info, quiet);
    if (*eval_cmd) return erd::cli::run_eval(eval, quiet);
    if (*train_cmd) return erd::cli::run_train(train, quiet);
    if (*bench_cmd) return erd::cli::run_bench(bench);
    if (*predict_cmd) return erd::cli::run_predict(predict, quiet);
    if (*generate_cmd) return erd::cli::run_generate(generate, quiet);
    if (*export_cmd) return erd::cli::run_export(export_flags, quiet);
    if (*render_cmd) return erd::cli::run_render(render, quiet);
    if (*plot_cmd) return erd::cli::run_plot(plot, quiet);
    if (*dataset_cmd) return erd::cli::run_dataset(dataset, quiet);
    if (*video_render_cmd) return erd::cli::run_video_render(video_render, quiet);
    if (*video_train_cmd) return erd::cli::run_video_train(video_train, quiet);
    if (*video_eval_cmd) return erd::cli::run_video_eval(video_eval, quiet);
    if (*windows_cmd) return erd::cli::run_windows(windows, quiet);
    if (*score_cmd) return erd::cli::run_score(score, quiet);
    return 2;
  } catch (const erd::Error& e) {
    std::cerr << "erd: error: " << e.what() << "\n";
    if (verbose)
      std::cerr << "  raised at " << e.where().file_name() << ":" << e.where().line() << "\n";
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "erd: internal error: " << e.what() << "\n";
    return 3;
  }
}
