// File: train/run_validation.h
//
// The validations of a network run, every `every` iterations (docs/spec/validation.md). On
// held-out data (--validate-on tails:N or subject:S) each is logged in holdout.csv, the best
// kept as best.safetensors (a tie keeps the earlier), and patience stops the run on them. On
// the test subject (test.csv) or a store's held-out streams (validation.csv) they are
// reported only: those never keep a model nor stop a run.
//
// A validation's best.safetensors is written before its rows reach holdout.csv, and both
// right after a checkpoint of the same iteration: a run killed between them resumes from that
// checkpoint, finds no row for it and validates it again (the same parameters, the same
// numbers), so the log and the file agree (resume_at).
//
// Every MPI rank validates (the windows are shared among them); rank 0 alone writes.
//
// RunValidator is what the loop of train/run_loop.h calls at a run's validation points;
// RunValidation is the mocap networks' (erd train), train/video_validation.h's VideoValidation
// video-train's.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "erd/train/run_log.h"

namespace erd::train {

enum class ValidationUse {
  kNone,
  kSelect,  // held-out data: holdout.csv, best.safetensors, patience
  kReport,  // the test subject or a store's held-out streams: reported only
};

struct ValidationOptions {
  ValidationUse use = ValidationUse::kNone;
  long long every = 0;  // iterations between validations; 0: none
  // What the console lines call the data: "held-out subject 9", "test subject 5", ...
  std::string label;
  std::string report_log;  // kReport: its log in the run folder (test.csv, validation.csv)
  long long patience = 0;  // kSelect: stop this many iterations after the best (0: never)
};

// How best.safetensors was chosen (its provenance's "selected").
inline constexpr const char* kBestSelected =
    "the lowest held-out score of the run (holdout.csv: the mean over the actions of the mean "
    "error at 80, 160, 320, 400, 560 and 1000 ms)";

// The validations of a run as the loop (train/run_loop.h) calls them. Each training step calls
// before_checkpoint, then (after the step's checkpoint and snapshot) after_step. A row logged
// before the checkpoint of its iteration is logged again by a run killed between them (it
// resumes from the checkpoint before and trims the row); one logged after it would be lost,
// so resume_at redoes a validation of the checkpoint's iteration that did not reach its log.
class RunValidator {
 public:
  virtual ~RunValidator() = default;
  // Before the first step of a run resumed at its checkpoint's `iteration`.
  virtual void resume_at(long long iteration) = 0;
  // After the training step that reached `iteration` (`done`: the run's last), before its
  // checkpoint.
  virtual void before_checkpoint(long long /*iteration*/, bool /*done*/) {}
  // After that step's checkpoint and snapshot.
  virtual void after_step(long long iteration, bool done) = 0;
  // Whether the run is to stop before its end (the loop asks before every step).
  virtual bool stopped_early() const = 0;
};

class RunValidation final : public RunValidator {
 public:
  // The present parameters' errors on the validation data, one entry per testable action.
  using Validate = std::function<std::vector<ActionErrors>()>;
  // Writes the run's present parameters, as selected at `iteration`, to `path`.
  using SaveBest = std::function<void(const std::filesystem::path& path, long long iteration)>;

  // `out`: the run folder; `resumed_at`: a resumed run's checkpoint iteration. Lines go to
  // `console` (nullptr: none), in place on a terminal (`tty`).
  RunValidation(const ValidationOptions& options, const std::filesystem::path& out,
                std::optional<long long> resumed_at, Validate validate, SaveBest save_best,
                std::ostream* console, bool tty);

  void after_step(long long iteration, bool done) override;
  // A resumed run whose checkpoint's validation did not reach holdout.csv does it again.
  void resume_at(long long iteration) override;
  // Whether patience has run out; says so on the console when it has.
  bool stopped_early() const override;

 private:
  void validate_holdout(long long iteration);
  void report(long long iteration);

  ValidationOptions options_;
  std::filesystem::path best_;
  Validate validate_;
  SaveBest save_best_;
  std::ostream* console_;
  bool tty_;
  std::optional<HoldoutLog> holdout_;
  std::ofstream report_;
};

}  // namespace erd::train
