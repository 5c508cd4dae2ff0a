#include "erd/cli/cmd_video_train.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "erd/cli/cmd_video.h"
#include "erd/cli/comma_list.h"
#include "erd/cli/progress.h"
#include "erd/cli/run_log.h"
#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/io/json.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"

namespace erd::cli {

CLI::App* add_video_train(CLI::App& app, VideoTrainFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-train", "Train the video tasks' per-frame detector on crops rendered from the mocap");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--task", f.task,
                  "pf: the two-scale per-frame detector; label / forecast: the video ERD labeller / "
                  "400 ms forecaster")
      ->check(CLI::IsMember({"pf", "label", "forecast"}))
      ->capture_default_str();
  cmd->add_option("--init", f.init, "ERD: the PF file its encoder starts from, or random")->capture_default_str();
  cmd->add_option("--clips", f.clips, "ERD: clips per step")->check(CLI::Range(1LL, 1000LL))->capture_default_str();
  cmd->add_option("--clip-steps", f.clip_steps, "ERD: 25 fps frames per training clip")
      ->check(CLI::Range(1LL, 1000LL))
      ->capture_default_str();
  cmd->add_option("--hidden", f.hidden, "ERD: LSTM units")->check(CLI::Range(1LL, 8192LL))->capture_default_str();
  cmd->add_option("--decoder", f.decoder, "ERD: first decoder layer")
      ->check(CLI::Range(1LL, 8192LL))
      ->capture_default_str();
  cmd->add_option("--test-clips", f.test_clips, "ERD: subject-5 clips of the test loss (Figure 3)")
      ->check(CLI::Range(1LL, 1000LL))
      ->capture_default_str();
  cmd->add_option("--validate-every", f.validate_every, "ERD: iterations between test losses")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--head", f.head,
               "ERD: add the detector's own conv6 maps to the decoder's, so that the LSTM learns a "
               "correction of the per-frame maps (ours, not the paper's)");
  cmd->add_option("--pool", f.pool,
                  "ERD: train on this many fixed videos only (the paper's FlicMotion run: 170), 0: all")
      ->check(CLI::Range(0LL, 1000000LL))
      ->capture_default_str();
  cmd->add_option("--pool-frames", f.pool_frames, "ERD: frames of each --pool video")
      ->check(CLI::Range(1LL, 100000LL))
      ->capture_default_str();
  cmd->add_option("--actions", f.actions, "Training actions, or all")->capture_default_str();
  cmd->add_option("--out", f.out, "Run folder")->capture_default_str();
  cmd->add_flag("--resume", f.resume, "Continue the run in --out from its last checkpoint");
  cmd->add_option("--iterations", f.iterations, "Adam steps")->capture_default_str();
  cmd->add_option("--batch", f.batch, "PF: crops per step")->check(CLI::PositiveNumber)->capture_default_str();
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
  add_render_options(*cmd, f.render);
  return cmd;
}

namespace {

nn::StepSchedule schedule_from(double lr, const std::string& drops) {
  nn::StepSchedule out{lr, {}};
  for (const auto& item : split_commas(drops)) {
    const auto colon = item.find(':');
    ERD_CHECK(colon != std::string::npos, ErrorKind::kInvalidArgument,
              "--lr-drops: expected ITERATION:FACTOR, got \"", item, "\"");
    out.boundaries.emplace_back(std::stoll(item.substr(0, colon)), std::stod(item.substr(colon + 1)));
  }
  return out;
}

// The loop both tasks share: steps, the CSV log, the progress line, checkpoints (and, for
// the ERD, the test loss every --validate-every iterations in its own CSV).
template <typename Trainer, typename Save, typename Validate>
void train_loop(Trainer& trainer, const std::filesystem::path& out, bool resume, long long checkpoint_every,
                long long validate_every, Index frames_per_step, bool quiet, const Save& save,
                const Validate& validate) {
  if (resume) trim_log(out / "log.csv", trainer.iteration());
  std::ofstream log(out / "log.csv", resume ? std::ios::app : std::ios::trunc);
  if (!resume) log << "iteration,loss,grad_norm,lr,seconds\n";
  StderrProgress progress(quiet);
  const auto start = std::chrono::steady_clock::now();
  const long long first = trainer.iteration(), total = trainer.config().iterations;
  progress.begin("iterations", total);
  while (!trainer.done()) {
    const auto r = trainer.step();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log << r.iteration << "," << r.loss << "," << r.grad_norm << "," << r.lr << "," << elapsed << "\n";
    progress.advance(r.iteration);
    if (!quiet && r.iteration % 50 == 0) {
      char line[160];
      std::snprintf(line, sizeof line, "iter %lld/%lld  loss %.4g  |g| %.3g  %.2f crops/s\n", r.iteration, total,
                    r.loss, r.grad_norm, static_cast<double>((r.iteration - first) * frames_per_step) / elapsed);
      std::cerr << line;
    }
    if (validate_every > 0 && (r.iteration % validate_every == 0 || trainer.done())) validate(r.iteration);
    if (r.iteration % checkpoint_every == 0 || trainer.done()) {
      log.flush();
      save(r.iteration);
    }
  }
  progress.end();
}

// The rendering is recorded only when it is not the default, so that the files of a default
// run read as they did before the rendering options.
std::string provenance_json(const VideoTrainFlags& f, std::uint64_t seed, long long iteration) {
  io::JsonValue::Object members = {{"seed", io::JsonValue::integer(static_cast<std::int64_t>(seed))},
                                   {"task", io::JsonValue::string(f.task)},
                                   {"actions", io::JsonValue::string(f.actions)},
                                   {"init", io::JsonValue::string(f.init)},
                                   {"iteration", io::JsonValue::integer(iteration)}};
  if (!f.render.is_default()) members.emplace_back("render", io::JsonValue::string(f.render.describe()));
  return io::to_json(io::JsonValue::object(std::move(members)));
}

// A resumed run keeps its rendering: the flags must ask for the one its checkpoint records.
void check_resumed_rendering(const VideoTrainFlags& f, const std::string& provenance,
                             const std::filesystem::path& file) {
  std::string recorded = "default";
  if (!provenance.empty()) {
    const io::JsonValue p = io::parse_json(provenance, file.string());
    if (const io::JsonValue* r = p.find("render")) recorded = r->as_string();
  }
  ERD_CHECK(recorded == f.render.describe(), ErrorKind::kInvalidArgument, "--resume: ", file.string(),
            " was rendered with \"", recorded, "\", the flags ask for \"", f.render.describe(), "\"");
}

int run_pf(const VideoTrainFlags& f, const std::filesystem::path& out, bool quiet) {
  const std::filesystem::path file = out / "checkpoint.safetensors";
  train::PoseTrainConfig tc;
  tc.batch = f.batch;
  tc.iterations = f.iterations;
  tc.lr = schedule_from(f.lr, f.lr_drops);
  tc.jitter = f.jitter;
  tc.seed = f.seed;
  std::unique_ptr<models::TwoScalePoseCnn> model;
  std::optional<train::PoseFile> resumed;
  if (f.resume) {
    resumed = train::load_pose_model(file);
    ERD_CHECK(resumed->train_config.has_value(), ErrorKind::kInvalidArgument, file.string(),
              " holds no training state (a final model?), cannot resume");
    check_resumed_rendering(f, resumed->provenance, file);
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
                              tc.seed, progress, f.render);
  train::PoseTrainer trainer(*model, data, tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  std::filesystem::create_directories(out);
  if (!quiet) {
    std::cerr << "video-train: pf, " << model->params().size() << " parameters, " << data.sequences()
              << " sequences x 4 cameras, batch " << tc.batch << ", " << tc.iterations << " iterations"
              << (resumed ? ", resuming at " + std::to_string(trainer.iteration()) : "")
              << (f.render.is_default() ? "" : "; rendering: " + f.render.describe()) << "\n";
  }
  train_loop(
      trainer, out, f.resume, f.checkpoint_every, 0, tc.batch, quiet,
      [&](long long it) { train::save_pose_model(file, *model, {&trainer, provenance_json(f, tc.seed, it)}); },
      [](long long) {});
  if (!quiet) std::cerr << "video-train: done; " << file.string() << "\n";
  return 0;
}

int run_erd(const VideoTrainFlags& f, const std::filesystem::path& out, bool quiet) {
  const std::filesystem::path file = out / "checkpoint.safetensors";
  train::VideoErdTrainConfig tc;
  tc.batch = f.clips;
  tc.steps = f.clip_steps;
  tc.ahead = f.task == "forecast" ? 10 : 0;  // 400 ms at 25 fps
  tc.iterations = f.iterations;
  tc.lr = schedule_from(f.lr, f.lr_drops);
  tc.jitter = f.jitter;
  tc.seed = f.seed;
  tc.init = f.init == "random" ? "random" : "pf";
  tc.pool = f.pool;
  tc.pool_frames = f.pool_frames;
  std::unique_ptr<models::VideoErd> model;
  std::optional<train::VideoErdFile> resumed;
  if (f.resume) {
    resumed = train::load_video_erd(file);
    ERD_CHECK(resumed->train_config.has_value(), ErrorKind::kInvalidArgument, file.string(),
              " holds no training state (a final model?), cannot resume");
    check_resumed_rendering(f, resumed->provenance, file);
    const long long iterations = tc.iterations;
    tc = *resumed->train_config;
    tc.iterations = iterations;
    model = std::move(resumed->model);
  } else {
    models::VideoErdConfig mc;
    mc.input = f.input;
    mc.hidden = f.hidden;
    mc.decoder = f.decoder;
    mc.head = f.head;
    std::optional<train::PoseFile> pf;
    if (f.init != "random") {
      pf = train::load_pose_model(f.init);
      mc.input = pf->model->fine().config().input;
      mc.channels = pf->model->fine().config().channels;
    }
    model = std::make_unique<models::VideoErd>(mc);
    Rng init = Rng(f.seed).split("init");
    model->init(init);
    if (pf) model->copy_encoder(*pf->model);
  }
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  StderrProgress progress(quiet);
  const auto actions = data::parse_actions(f.actions);
  const train::VideoData data(dataset, data::standard_split().train, actions, tc.seed, progress, f.render);
  // Figure 3's test loss: fixed clips of the test subject, the same every run.
  const train::VideoData test(dataset, {5}, actions, tc.seed, progress, f.render);
  const train::VideoClipSet test_clips =
      train::fixed_clips(test, f.test_clips, tc.steps, tc.ahead, model->config().input, model->grid());
  train::VideoErdTrainer trainer(*model, data, tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  std::filesystem::create_directories(out);
  if (f.resume) trim_log(out / "test.csv", trainer.iteration());
  std::ofstream test_log(out / "test.csv", f.resume ? std::ios::app : std::ios::trunc);
  if (!f.resume) test_log << "iteration,test_loss\n";
  if (!quiet) {
    std::cerr << "video-train: " << f.task << " ERD (encoder from " << tc.init << (model->config().head ? ", with the per-frame head" : "") << "), " << model->params().size()
              << " parameters, " << data.sequences() << " sequences x 4 cameras, " << tc.batch << " clips of "
              << tc.steps << " frames"
              << (tc.pool > 0 ? " cut from " + std::to_string(tc.pool) + " videos of " +
                                    std::to_string(tc.pool_frames) + " frames"
                              : std::string())
              << ", " << tc.iterations << " iterations"
              << (resumed ? ", resuming at " + std::to_string(trainer.iteration()) : "")
              << (f.render.is_default() ? "" : "; rendering: " + f.render.describe()) << "\n";
  }
  train_loop(
      trainer, out, f.resume, f.checkpoint_every, f.validate_every, tc.batch * tc.steps, quiet,
      [&](long long it) { train::save_video_erd(file, *model, {&trainer, tc.ahead, provenance_json(f, tc.seed, it)}); },
      [&](long long it) {
        const double loss = trainer.loss_on(test_clips);
        test_log << it << "," << loss << "\n" << std::flush;
        if (!quiet) std::cerr << "test loss at " << it << ": " << loss << "\n";
      });
  if (!quiet) std::cerr << "video-train: done; " << file.string() << "\n";
  return 0;
}

}  // namespace

int run_video_train(const VideoTrainFlags& f, bool quiet) {
  namespace fs = std::filesystem;
  const fs::path out(f.out), file = out / "checkpoint.safetensors";
  ERD_CHECK(f.resume || !fs::exists(file), ErrorKind::kInvalidArgument, file.string(),
            " exists: pass --resume to continue that run, or choose another --out");
  ERD_CHECK(!f.resume || fs::exists(file), ErrorKind::kInvalidArgument, "--resume: ", file.string(),
            " does not exist");
  return f.task == "pf" ? run_pf(f, out, quiet) : run_erd(f, out, quiet);
}

}  // namespace erd::cli
