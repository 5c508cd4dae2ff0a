#include "erd/cli/cmd_video_train.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "erd/cli/comma_list.h"
#include "erd/cli/progress.h"
#include "erd/cli/run_log.h"
#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/io/json.h"
#include "erd/train/pose_training.h"

namespace erd::cli {

CLI::App* add_video_train(CLI::App& app, VideoTrainFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-train", "Train the video tasks' per-frame detector on crops rendered from the mocap");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--task", f.task, "pf: the two-scale per-frame detector")
      ->check(CLI::IsMember({"pf"}))
      ->capture_default_str();
  cmd->add_option("--actions", f.actions, "Training actions, or all")->capture_default_str();
  cmd->add_option("--out", f.out, "Run folder")->capture_default_str();
  cmd->add_flag("--resume", f.resume, "Continue the run in --out from its last checkpoint");
  cmd->add_option("--iterations", f.iterations, "Adam steps")->capture_default_str();
  cmd->add_option("--batch", f.batch, "Crops per step")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--lr", f.lr, "Adam learning rate")->capture_default_str();
  cmd->add_option("--lr-drops", f.lr_drops, "ITERATION:FACTOR,...")->capture_default_str();
  cmd->add_option("--jitter", f.jitter, "Person-box jitter (fraction of its side)")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  cmd->add_option("--input", f.input, "Fine crop side (the coarse one is half)")
      ->check(CLI::Range(48LL, 512LL))
      ->capture_default_str();
  cmd->add_option("--seed", f.seed, "Seed of initialisation, samples, looks and noise")
      ->capture_default_str();
  cmd->add_option("--checkpoint-every", f.checkpoint_every, "Iterations between checkpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return cmd;
}

int run_video_train(const VideoTrainFlags& f, bool quiet) {
  namespace fs = std::filesystem;
  const fs::path out(f.out), file = out / "checkpoint.safetensors";
  ERD_CHECK(f.resume || !fs::exists(file), ErrorKind::kInvalidArgument, file.string(),
            " exists: pass --resume to continue that run, or choose another --out");
  ERD_CHECK(!f.resume || fs::exists(file), ErrorKind::kInvalidArgument, "--resume: ", file.string(),
            " does not exist");
  train::PoseTrainConfig tc;
  tc.batch = f.batch;
  tc.iterations = f.iterations;
  tc.lr.base = f.lr;
  tc.lr.boundaries.clear();
  for (const auto& item : split_commas(f.lr_drops)) {
    const auto colon = item.find(':');
    ERD_CHECK(colon != std::string::npos, ErrorKind::kInvalidArgument,
              "--lr-drops: expected ITERATION:FACTOR, got \"", item, "\"");
    tc.lr.boundaries.emplace_back(std::stoll(item.substr(0, colon)), std::stod(item.substr(colon + 1)));
  }
  tc.jitter = f.jitter;
  tc.seed = f.seed;
  std::unique_ptr<models::TwoScalePoseCnn> model;
  std::optional<train::PoseFile> resumed;
  if (f.resume) {
    resumed = train::load_pose_model(file);
    ERD_CHECK(resumed->train_config.has_value(), ErrorKind::kInvalidArgument, file.string(),
              " holds no training state (a final model?), cannot resume");
    const long long iterations = tc.iterations;
    tc = *resumed->train_config;  // the run continues its own recipe; only its length may change
    tc.iterations = iterations;
    model = std::move(resumed->model);
  } else {
    model = std::make_unique<models::TwoScalePoseCnn>(14, f.input);
    Rng init = Rng(f.seed).split("init");
    model->init(init);
  }
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  StderrProgress progress(quiet);
  const train::VideoData data(dataset, data::standard_split().train, data::parse_actions(f.actions),
                              tc.seed, progress);
  train::PoseTrainer trainer(*model, data, tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  fs::create_directories(out);
  if (f.resume) trim_log(out / "log.csv", trainer.iteration());
  std::ofstream log(out / "log.csv", f.resume ? std::ios::app : std::ios::trunc);
  if (!f.resume) log << "iteration,loss,grad_norm,lr,seconds\n";
  if (!quiet) {
    std::cerr << "video-train: pf, " << model->params().size() << " parameters, " << data.sequences()
              << " sequences x 4 cameras, batch " << tc.batch << ", " << tc.iterations << " iterations"
              << (resumed ? ", resuming at " + std::to_string(trainer.iteration()) : "") << "\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const long long first = trainer.iteration();
  progress.begin("iterations", tc.iterations);
  while (!trainer.done()) {
    const train::PoseStepReport r = trainer.step();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log << r.iteration << "," << r.loss << "," << r.grad_norm << "," << r.lr << "," << elapsed << "\n";
    progress.advance(r.iteration);
    if (!quiet && r.iteration % 50 == 0) {
      char line[160];
      std::snprintf(line, sizeof line, "iter %lld/%lld  loss %.4g  |g| %.3g  %.2f crops/s\n",
                    r.iteration, tc.iterations, r.loss, r.grad_norm,
                    static_cast<double>((r.iteration - first) * tc.batch) / elapsed);
      std::cerr << line;
    }
    if (r.iteration % f.checkpoint_every == 0 || trainer.done()) {
      log.flush();
      const std::string prov = io::to_json(io::JsonValue::object(
          {{"seed", io::JsonValue::integer(static_cast<std::int64_t>(tc.seed))},
           {"actions", io::JsonValue::string(f.actions)},
           {"iteration", io::JsonValue::integer(r.iteration)}}));
      train::save_pose_model(file, *model, {&trainer, prov});
    }
  }
  progress.end();
  if (!quiet) std::cerr << "video-train: done; " << file.string() << "\n";
  return 0;
}

}  // namespace erd::cli
