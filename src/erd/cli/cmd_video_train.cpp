#include "erd/cli/cmd_video_train.h"

#include <filesystem>
#include <iostream>

#include "erd/cli/cmd_video.h"
#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/data/validation_split.h"
#include "erd/io/json.h"
#include "erd/train/pose_training.h"
#include "erd/train/resume_check.h"
#include "erd/train/video_erd_training.h"
#include "erd/train/video_validation.h"

namespace erd::cli {

CLI::App* add_video_train(CLI::App& app, VideoTrainFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-train", "Train the video tasks' per-frame detector on crops rendered from the mocap");
  add_data_flags(*cmd, f.data);
  cmd->add_option(
         "--task", f.task,
         "pf: the two-scale per-frame detector; label / forecast: the video ERD labeller / "
         "400 ms forecaster")
      ->check(CLI::IsMember({"pf", "label", "forecast"}))
      ->capture_default_str();
  cmd->add_option(
         "--init", f.init,
         "ERD: what the network starts from: a PF file (its conv1-5 copied), a video-ERD "
         "labeller file (all its weights copied; its architecture flags must be repeated), "
         "or random. PF: a PF file to fine-tune (default: its own initialisation)")
      ->capture_default_str()
      ->each([&f](const std::string&) { f.init_given = true; });
  cmd->add_option("--clips", f.clips, "ERD: clips per step")
      ->check(CLI::Range(1LL, 1000LL))
      ->capture_default_str();
  cmd->add_option("--clip-steps", f.clip_steps, "ERD: 25 fps frames per training clip")
      ->check(CLI::Range(1LL, 1000LL))
      ->capture_default_str();
  cmd->add_option("--hidden", f.hidden,
                  "ERD: LSTM units (1024 with --reduce 64: 84M input weights)")
      ->check(CLI::Range(1LL, 8192LL))
      ->capture_default_str();
  cmd->add_option("--decoder", f.decoder, "ERD: first decoder layer")
      ->check(CLI::Range(1LL, 8192LL))
      ->capture_default_str();
  cmd->add_option(
         "--test-clips", f.test_clips,
         "Subject-5 (the test subject's) clips of --clip-steps frames whose loss is logged every "
         "--validate-every in test.csv, reported only, never selecting a model (Figure 3); 0: off")
      ->check(CLI::Range(0LL, 1000LL))
      ->capture_default_str();
  cmd->add_option(
         "--validate-every", f.validate_every,
         "Iterations between scorings of the held-out and test clips; with --holdout-subject "
         "a multiple of --checkpoint-every")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--validate-on", f.validate_on,
                  "subject:S leaves training subject S (1, 6, 7, 8, 9 or 11) out of training and "
                  "keeps the parameters of its best PCK@0.2 (all joints; ties: the lower loss) as "
                  "best.safetensors, every validation logged in holdout.csv; test scores the test "
                  "subject's clips (--test-clips, else --holdout-clips of them) into test.csv, "
                  "reported only; none: neither. Default subject:9 (docs/spec/validation.md)");
  cmd->add_option("--holdout-subject", f.holdout_subject,
                  "The older spelling of --validate-on subject:S")
      ->check(CLI::IsMember({1, 6, 7, 8, 9, 11}));
  cmd->add_option("--holdout-clips", f.holdout_clips,
                  "Clips of --clip-steps frames of the --holdout-subject, drawn once from --seed, "
                  "without jitter (the PF scores their frames one by one, the same crops)")
      ->check(CLI::Range(1LL, 1000LL))
      ->capture_default_str();
  cmd->add_flag(
      "--head", f.head,
      "ERD: add the detector's own conv6 maps to the decoder's, so that the LSTM learns a "
      "correction of the per-frame maps (ours, not the paper's; default off)");
  cmd->add_option("--freeze-encoder", f.freeze_encoder,
                  "ERD: the first N iterations train only the new layers (conv1-5 of both scales "
                  "kept as they are), then everything")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option(
         "--encoder-lr-scale", f.encoder_lr_scale,
         "ERD: the encoder's (conv1-5's) learning rate as a multiple of the new layers' (0: "
         "frozen throughout)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option(
         "--reduce", f.reduce,
         "ERD: a learned 1x1 convolution of each scale's CONV5 to this many channels at its "
         "full resolution as the LSTM's input, instead of 2x2 max pooling (0: pooling)")
      ->check(CLI::Range(0LL, 4096LL))
      ->capture_default_str();
  cmd->add_flag(
      "--no-context", f.no_context,
      "ERD: reset the LSTM state at every frame instead of every clip: the control without "
      "temporal context, the same network and recipe (default off)");
  cmd->add_option("--pool", f.pool,
                  "Train on this many fixed videos only (the paper's FlicMotion run: 170; the "
                  "same videos for the PF and the ERD of one seed), 0: all")
      ->check(CLI::Range(0LL, 1000000LL))
      ->capture_default_str();
  cmd->add_option("--pool-frames", f.pool_frames, "Frames of each --pool video")
      ->check(CLI::Range(1LL, 100000LL))
      ->capture_default_str();
  cmd->add_option("--actions", f.actions, "Training actions, or all")->capture_default_str();
  cmd->add_option("--out", f.out, "Run folder")->capture_default_str();
  cmd->add_flag("--resume", f.resume, "Continue the run in --out from its last checkpoint");
  cmd->add_option("--iterations", f.iterations, "Adam steps")->capture_default_str();
  cmd->add_option("--batch", f.batch, "PF: crops per step")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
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
    out.boundaries.emplace_back(std::stoll(item.substr(0, colon)),
                                std::stod(item.substr(colon + 1)));
  }
  return out;
}

// The run's training data (the training subjects less the held-out one) and its clip sets.
struct RunData {
  train::VideoData train;
  train::VideoScoredClips scored;
};
RunData load_run_data(const VideoTrainFlags& f, std::uint64_t seed, int holdout_subject,
                      long long holdout_clips, Index steps, Index ahead, Index input, Index grid,
                      ProgressSink& progress) {
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  const auto actions = data::parse_actions(f.actions);
  RunData d{train::VideoData(dataset, train::training_subjects(holdout_subject), actions, seed,
                             progress, f.render),
            {}};
  if (f.test_clips >
      0) {  // Figure 3's test loss: fixed clips of the test subject, the same every run
    const train::VideoData test(dataset, data::standard_split().test, actions, seed, progress,
                                f.render);
    d.scored.test = train::fixed_clips(test, f.test_clips, steps, ahead, input, grid);
  }
  if (holdout_subject > 0) {
    const train::VideoData held(dataset, {holdout_subject}, actions, seed, progress, f.render);
    d.scored.holdout = train::seeded_clips(held, holdout_clips, steps, ahead, input, grid, seed);
    d.scored.holdout_subject = holdout_subject;
  }
  return d;
}

// The loop both tasks share with erd train (train/run_loop.h, through train/video_validation.h),
// with the run folder's flags.
template <typename Trainer, typename Save>
void run_loop(Trainer& trainer, const VideoTrainFlags& f, const std::filesystem::path& out,
              const RunData& d, std::optional<long long> resumed_end, Index frames_per_step,
              bool quiet, ProgressSink& progress, Save save) {
  train::VideoRunOptions o;
  o.out = out;
  o.validate_every = f.validate_every;
  o.checkpoint_every = f.checkpoint_every;
  o.resumed_end = resumed_end;
  o.frames_per_step = frames_per_step;
  o.console = quiet ? nullptr : &std::cerr;
  train::VideoTrainerRun<Trainer, Save> model(trainer, std::move(save));
  train::run_video_training(model, d.scored, o, progress);
}

// The rendering and the options after it are recorded only when they are not the default, so
// that the files of a default run read as they did before them.
std::string provenance_json(const VideoTrainFlags& f, std::uint64_t seed, long long iteration) {
  using io::JsonValue;
  JsonValue::Object members = {
      {"seed", JsonValue::integer(static_cast<std::int64_t>(seed))},
      {"task", JsonValue::string(f.task)},
      {"actions", JsonValue::string(f.actions)},
      {"init", JsonValue::string(f.task != "pf" || f.init_given ? f.init : std::string("random"))},
      {"iteration", JsonValue::integer(iteration)}};
  if (!f.render.is_default())
    members.emplace_back("render", JsonValue::string(f.render.describe()));
  if (f.holdout_subject > 0) {
    members.emplace_back("holdout_subject", JsonValue::integer(f.holdout_subject));
    members.emplace_back("holdout_clips", JsonValue::integer(f.holdout_clips));
  }
  using data::ValidationKind;
  const data::ValidationSplit validated =
      f.holdout_subject > 0 ? data::ValidationSplit{ValidationKind::kSubject, 0, f.holdout_subject}
      : f.test_clips > 0    ? data::ValidationSplit{ValidationKind::kTest, 0, 0}
                            : data::ValidationSplit{};
  members.emplace_back("validated_on", JsonValue::string(validated.spec()));
  if (f.task != "pf") {
    if (f.freeze_encoder > 0)
      members.emplace_back("freeze_encoder", JsonValue::integer(f.freeze_encoder));
    if (f.encoder_lr_scale != 1.0)
      members.emplace_back("encoder_lr_scale", JsonValue::number(f.encoder_lr_scale));
    if (f.reduce > 0) members.emplace_back("reduce", JsonValue::integer(f.reduce));
    if (f.no_context) members.emplace_back("no_context", JsonValue::boolean(true));
  }
  return io::to_json(JsonValue::object(std::move(members)));
}

int run_pf(const VideoTrainFlags& f, const std::filesystem::path& out, bool quiet) {
  const std::filesystem::path file = out / "checkpoint.safetensors";
  train::PoseTrainConfig tc;
  tc.batch = f.batch;
  tc.iterations = f.iterations;
  tc.lr = schedule_from(f.lr, f.lr_drops);
  tc.jitter = f.jitter;
  tc.seed = f.seed;
  tc.holdout_subject = f.holdout_subject;
  tc.holdout_clips = f.holdout_subject > 0 ? f.holdout_clips : 0;
  tc.holdout_steps = f.holdout_subject > 0 ? f.clip_steps : 0;
  tc.pool = f.pool;
  tc.pool_frames = f.pool_frames;
  if (f.init_given && f.init != "random") tc.init = f.init;
  std::unique_ptr<models::TwoScalePoseCnn> model;
  std::optional<train::PoseFile> resumed;
  std::optional<long long> resumed_end;
  if (f.resume) {
    resumed = train::load_pose_model(file);
    train::check_resumable(resumed->train_config.has_value(), file);
    train::check_resumed_rendering(resumed->provenance, f.render, file);
    const train::PoseTrainConfig& r = *resumed->train_config;
    train::check_kept_flags(train::kept_flags(r, tc), file);
    resumed_end = r.iterations;
    tc = r;  // the run continues its own recipe; only its length may change
    tc.iterations = f.iterations;
    model = std::move(resumed->model);
  } else if (!tc.init.empty()) {
    // A fine-tune: the file's network and parameters, a fresh optimiser.
    model = std::move(train::load_pose_model(tc.init).model);
  } else {
    model = std::make_unique<models::TwoScalePoseCnn>(14, f.input);
    Rng init = Rng(f.seed).split("init");
    model->init(init);
  }
  StderrProgress progress(quiet);
  const RunData d = load_run_data(f, tc.seed, tc.holdout_subject, tc.holdout_clips, f.clip_steps, 0,
                                  model->fine().config().input, model->grid(), progress);
  train::PoseTrainer trainer(*model, d.train, tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  std::filesystem::create_directories(out);
  if (!quiet) {
    std::cerr << "video-train: pf, " << model->params().size() << " parameters, "
              << d.train.sequences() << " sequences x 4 cameras, batch " << tc.batch << ", "
              << tc.iterations << " iterations"
              << (tc.init.empty() ? "" : ", fine-tuning " + tc.init)
              << (tc.pool > 0 ? ", crops of " + std::to_string(tc.pool) + " videos of " +
                                    std::to_string(tc.pool_frames) + " frames"
                              : "")
              << (resumed ? ", resuming at " + std::to_string(trainer.iteration()) : "")
              << (f.render.is_default() ? "" : "; rendering: " + f.render.describe()) << "\n";
  }
  run_loop(trainer, f, out, d, resumed_end, tc.batch, quiet, progress,
           [&](const std::filesystem::path& path, long long it, bool with_state) {
             train::save_pose_model(
                 path, *model, {with_state ? &trainer : nullptr, provenance_json(f, tc.seed, it)});
           });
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
  tc.pool = f.pool;
  tc.pool_frames = f.pool_frames;
  tc.freeze_encoder = f.freeze_encoder;
  tc.encoder_lr_scale = f.encoder_lr_scale;
  tc.holdout_subject = f.holdout_subject;
  tc.holdout_clips = f.holdout_subject > 0 ? f.holdout_clips : 0;
  std::unique_ptr<models::VideoErd> model;
  std::optional<train::VideoErdFile> resumed;
  std::optional<long long> resumed_end;
  if (f.resume) {
    resumed = train::load_video_erd(file);
    train::check_resumable(resumed->train_config.has_value(), file);
    train::check_resumed_rendering(resumed->provenance, f.render, file);
    const train::VideoErdTrainConfig& r = *resumed->train_config;
    models::VideoErdConfig asked;  // the network is the file's; these must be its own
    asked.reduce = f.reduce;
    asked.no_context = f.no_context;
    train::check_kept_flags(train::kept_flags(r, resumed->model->config(), tc, asked), file);
    resumed_end = r.iterations;
    tc = r;
    tc.iterations = f.iterations;
    model = std::move(resumed->model);
  } else {
    models::VideoErdConfig mc;
    mc.input = f.input;
    mc.hidden = f.hidden;
    mc.decoder = f.decoder;
    mc.head = f.head;
    mc.reduce = f.reduce;
    mc.no_context = f.no_context;
    train::VideoErdStart start = train::start_video_erd(mc, f.init, f.seed);
    model = std::move(start.model);
    tc.init = start.init;
  }
  StderrProgress progress(quiet);
  const RunData d = load_run_data(f, tc.seed, tc.holdout_subject, tc.holdout_clips, tc.steps,
                                  tc.ahead, model->config().input, model->grid(), progress);
  train::VideoErdTrainer trainer(*model, d.train, tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  std::filesystem::create_directories(out);
  if (!quiet) {
    const models::VideoErdConfig& mc = model->config();
    std::cerr
        << "video-train: " << f.task << " ERD (from " << tc.init
        << (mc.head ? ", with the per-frame head" : "")
        << (mc.reduce > 0 ? ", CONV5 reduced to " + std::to_string(mc.reduce) + " channels" : "")
        << (mc.no_context ? ", no temporal context" : "") << "), " << model->params().size()
        << " parameters, " << d.train.sequences() << " sequences x 4 cameras, " << tc.batch
        << " clips of " << tc.steps << " frames"
        << (tc.pool > 0 ? " cut from " + std::to_string(tc.pool) + " videos of " +
                              std::to_string(tc.pool_frames) + " frames"
                        : std::string())
        << ", " << tc.iterations << " iterations"
        << (tc.freeze_encoder > 0 ? ", encoder frozen for " + std::to_string(tc.freeze_encoder)
                                  : "")
        << (tc.encoder_lr_scale != 1.0 ? ", encoder lr x " + train::flag_text(tc.encoder_lr_scale)
                                       : "")
        << (resumed ? ", resuming at " + std::to_string(trainer.iteration()) : "")
        << (f.render.is_default() ? "" : "; rendering: " + f.render.describe()) << "\n";
  }
  run_loop(trainer, f, out, d, resumed_end, tc.batch * tc.steps, quiet, progress,
           [&](const std::filesystem::path& path, long long it, bool with_state) {
             train::save_video_erd(
                 path, *model,
                 {with_state ? &trainer : nullptr, tc.ahead, provenance_json(f, tc.seed, it)});
           });
  if (!quiet) std::cerr << "video-train: done; " << file.string() << "\n";
  return 0;
}

}  // namespace

namespace {

// --validate-on and its older spelling --holdout-subject, resolved into the flags the tasks
// read: holdout_subject (0: none) and test_clips (docs/spec/validation.md).
VideoTrainFlags resolve_validation(const VideoTrainFlags& given) {
  VideoTrainFlags f = given;
  ERD_CHECK(
      given.validate_on.empty() || given.holdout_subject == 0, ErrorKind::kInvalidArgument,
      "--validate-on and --holdout-subject: one validation choice at a time (--holdout-subject "
      "S is --validate-on subject:S)");
  if (given.holdout_subject > 0) return f;
  const data::ValidationSplit v = given.validate_on.empty()
                                      ? data::default_validation_split()
                                      : data::parse_validation_split(given.validate_on);
  ERD_CHECK(v.kind != data::ValidationKind::kTails, ErrorKind::kInvalidArgument, "--validate-on ",
            given.validate_on,
            ": video-train holds out subjects, not tails (its clips are drawn "
            "from whole sequences); subject:S, test or none");
  if (v.kind == data::ValidationKind::kSubject) f.holdout_subject = v.subject;
  if (v.kind == data::ValidationKind::kTest && f.test_clips == 0) f.test_clips = f.holdout_clips;
  return f;
}

}  // namespace

int run_video_train(const VideoTrainFlags& given, bool quiet) {
  namespace fs = std::filesystem;
  const VideoTrainFlags f = resolve_validation(given);
  const fs::path out(f.out), file = out / "checkpoint.safetensors";
  ERD_CHECK(f.resume || !fs::exists(file), ErrorKind::kInvalidArgument, file.string(),
            " exists: pass --resume to continue that run, or choose another --out");
  ERD_CHECK(!f.resume || fs::exists(file), ErrorKind::kInvalidArgument, "--resume: ", file.string(),
            " does not exist");
  if (f.task == "pf") {
    for (const auto& [flag, set] :
         {std::pair{"--freeze-encoder", f.freeze_encoder > 0},
          std::pair{"--encoder-lr-scale", f.encoder_lr_scale != 1.0},
          std::pair{"--reduce", f.reduce > 0}, std::pair{"--no-context", f.no_context}})
      ERD_CHECK(!set, ErrorKind::kInvalidArgument, flag,
                " is for --task label or forecast (the video ERD), not pf");
  }
  // best.safetensors is written only where a checkpoint is, so that a resumed run can always
  // redo the last validation from its checkpoint (train/video_validation.h).
  ERD_CHECK(f.holdout_subject == 0 || f.validate_every % f.checkpoint_every == 0,
            ErrorKind::kInvalidArgument, "--validate-on subject:", f.holdout_subject,
            " needs --validate-every to be a multiple of --checkpoint-every (now ",
            f.validate_every, " and ", f.checkpoint_every, ")");
  return f.task == "pf" ? run_pf(f, out, quiet) : run_erd(f, out, quiet);
}

}  // namespace erd::cli
