// File: train/run_loop.h
//
// The one loop of a training run, erd train's networks (the ERD family, the MLP) and
// video-train's (the per-frame detector, the video ERD) alike: training steps until the
// trainer is done or its validations stop it (patience, train/run_validation.h), each logged as
// a row of log.csv in the run folder; a checkpoint every `checkpoint_every` iterations and at
// the end, and a snapshot-<iteration>.safetensors model file every `keep_every`; the
// validations, through a RunValidator; and progress lines on the console. What is particular
// to a model (its step, its files) comes in through RunModel, what is particular to its
// validations through the RunValidator (RunValidation for erd train's networks,
// train/video_validation.h's VideoValidation for video-train's).
//
// A resumed run (a trainer restored from checkpoint.safetensors) continues at its
// checkpoint's iteration: the logs are trimmed to it, and the validator's resume_at redoes a
// validation of that iteration that did not reach its log before the first step. Under MPI
// every rank steps and validates; rank 0 alone writes.
//
//   RunOptions o;
//   o.out = "runs/erd";
//   o.checkpoint_every = 250;
//   run_training(model, o, progress);  // model: a NetworkRunModel over a Trainer
//   run_training(model, validator, o, progress);  // any RunModel and RunValidator
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "erd/core/progress.h"
#include "erd/train/run_log.h"
#include "erd/train/run_validation.h"

namespace erd::train {

// One training step, as log.csv records it.
struct RunStep {
  long long iteration = 0;  // steps done after this one
  double loss = 0.0;
  double grad_norm = 0.0;  // before clipping
  double lr = 0.0;
  double noise = 0.0;  // the denoising curriculum's std (the ERD family's; RunOptions::log_noise)
};

// "selected" of the provenance of a model file holding the parameters of the iteration it
// was written at (checkpoints, snapshots).
inline constexpr const char* kIterationSelected = "the run's parameters at this iteration";

// A trainer and its model files, as the loop drives them.
class RunModel {
 public:
  virtual ~RunModel() = default;
  virtual long long iteration() const = 0;  // steps done
  virtual bool done() const = 0;
  virtual RunStep step() = 0;
  // The parameters and the training state, which a resumed run continues from exactly.
  virtual void save_checkpoint(const std::filesystem::path& path) = 0;
  // The present parameters as a model file, without training state; `selected` says in its
  // provenance how they were chosen (kIterationSelected, kBestSelected).
  virtual void save_parameters(const std::filesystem::path& path, long long iteration,
                               const char* selected) = 0;
};

// One of erd train's networks, which RunValidation validates on mocap.
class NetworkRunModel : public RunModel {
 public:
  // The present parameters' errors on the validation data, one entry per testable action.
  virtual std::vector<ActionErrors> validate() = 0;
};

enum class ProgressStyle {
  // The ERD family's: a line every 10 iterations and at the last (every one, redrawn in
  // place, on a terminal) with the loss, gradient norm, rate, noise level and time left.
  kLines,
  // The MLP's: the ProgressSink's bar, and a line every 500 iterations.
  kBar,
  // video-train's: the ProgressSink's bar, a line every 50 iterations with the crops per
  // second (RunOptions::frames_per_step), and no closing line.
  kCrops,
};

struct RunOptions {
  std::filesystem::path out;  // the run folder
  long long iterations = 0;   // the trainer's length, for the progress lines
  long long checkpoint_every = 250;
  long long keep_every = 0;  // snapshots; 0: none
  bool resumed = false;      // the trainer was restored from out/checkpoint.safetensors
  bool log_noise = false;    // log.csv has a noise column
  // erd train's validations (the run_training that makes a RunValidation of them).
  ValidationOptions validation;
  ProgressStyle progress = ProgressStyle::kLines;
  long long frames_per_step = 1;  // kCrops: crops per step, for the rate
  // Progress and validation lines, into the caller's stream (erd train's stderr): library
  // code never prints on its own (docs/style.md 3). nullptr: none (--quiet).
  std::ostream* console = nullptr;
  bool tty = false;  // the console is a terminal: lines are redrawn in place
};

// Runs `model` to its end (or to the stop `validator` asks for); `progress` draws the bar of
// kBar and kCrops.
void run_training(RunModel& model, RunValidator& validator, const RunOptions& options,
                  ProgressSink& progress);
// The same with erd train's validations: RunValidation of options.validation on
// model.validate().
void run_training(NetworkRunModel& model, const RunOptions& options, ProgressSink& progress);

// A time left: "1h05m" from an hour on, else "4m07s"; "?" when negative or not finite.
std::string format_duration(double seconds);

}  // namespace erd::train
