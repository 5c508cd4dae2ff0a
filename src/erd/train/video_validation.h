// File: train/video_validation.h
//
// video-train's runs (the per-frame detector and the video ERD alike; ERD paper section 3.2,
// docs/spec/video.md 1.3, 4.6) on the one loop of train/run_loop.h: Adam steps logged in
// log.csv, checkpoints, and VideoValidation, the validator of their scored clips: the test
// subject's loss in test.csv (Figure 3, reported only, never selecting a model), and the
// validation on a held-out training subject (docs/spec/validation.md) logged in holdout.csv,
// whose best PCK@0.2 is kept as best.safetensors. What is particular to a task (its trainer,
// its model files) comes in through VideoRunModel.
//
// A step's test loss is logged before the checkpoint of its iteration (a run killed between
// them trims it and logs it again). A validation's best.safetensors is written before its row
// reaches holdout.csv, and both right after the checkpoint of the same iteration (validations
// fall on checkpoints): a run killed between them resumes from that checkpoint, finds no row
// for it and validates it again (the same parameters, the same numbers), so the log and the
// file agree.
//
//   VideoRunOptions o;
//   o.out = "runs/pf";
//   o.validate_every = o.checkpoint_every = 250;
//   VideoTrainerRun model(trainer, save);  // save(path, iteration, with_state)
//   run_video_training(model, scored, o, progress);
#pragma once

#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <optional>
#include <utility>

#include "erd/core/progress.h"
#include "erd/core/types.h"
#include "erd/train/run_loop.h"
#include "erd/train/run_validation.h"
#include "erd/train/video_data.h"

namespace erd::train {

// holdout.csv: the held-out subject's loss and PCK@0.2 at every validation, written with 17
// significant digits so that a resumed run reads back exactly the scores it had computed, and
// with them which iteration best.safetensors holds.
class VideoHoldoutLog {
 public:
  static constexpr const char* kHeader = "iteration,holdout_loss,holdout_pck_0.2";
  // A resumed run reads back the rows (the caller trims them to its checkpoint first,
  // train/run_log.h); a new one starts the file. kParse on a row that is not one.
  VideoHoldoutLog(const std::filesystem::path& path, bool resume);
  // Whether a validation of this score would be the best so far (better_score; the first
  // always is).
  bool improves(const ClipScore& s) const;
  // Logs one validation (its row reaches the disk before this returns).
  void record(long long iteration, const ClipScore& s);
  long long last_iteration() const { return last_; }  // -1: none yet
  long long best_iteration() const { return best_iteration_; }
  const ClipScore& best() const { return best_; }

 private:
  void note(long long iteration, const ClipScore& s);
  void read(const std::filesystem::path& path);

  std::ofstream out_;
  long long last_ = -1, best_iteration_ = -1;
  ClipScore best_;
};

// What a run is scored on besides its training loss: the test subject's clips (reported
// only) and the held-out subject's (model selection), each when asked for.
struct VideoScoredClips {
  std::optional<VideoClipSet> test, holdout;
  int holdout_subject = 0;
};

// A trainer and its model files, as the loop drives them, and its scoring of clips.
class VideoRunModel : public RunModel {
 public:
  virtual long long iterations() const = 0;  // the run's length
  virtual ClipScore score(const VideoClipSet& set) = 0;
};

// A VideoRunModel over a PoseTrainer or a VideoErdTrainer (anything with their step, score,
// iteration, done and config().iterations) and a save(path, iteration, with_state).
template <typename Trainer, typename Save>
class VideoTrainerRun final : public VideoRunModel {
 public:
  VideoTrainerRun(Trainer& trainer, Save save) : trainer_(trainer), save_(std::move(save)) {}
  long long iteration() const override { return trainer_.iteration(); }
  long long iterations() const override { return trainer_.config().iterations; }
  bool done() const override { return trainer_.done(); }
  RunStep step() override {
    const auto r = trainer_.step();
    return {r.iteration, r.loss, r.grad_norm, r.lr, 0.0};
  }
  ClipScore score(const VideoClipSet& set) override { return trainer_.score(set); }
  void save_checkpoint(const std::filesystem::path& path) override {
    save_(path, trainer_.iteration(), true);
  }
  // The task's save writes its own provenance, so `selected` is not needed.
  void save_parameters(const std::filesystem::path& path, long long iteration,
                       const char* /*selected*/) override {
    save_(path, iteration, false);
  }

 private:
  Trainer& trainer_;
  Save save_;
};

struct VideoRunOptions {
  std::filesystem::path out;  // the run folder (it exists)
  long long validate_every = 250, checkpoint_every = 250;
  // A resumed run (the trainer restored from out/checkpoint.safetensors): the iterations it
  // was asked for before, where it validated too.
  std::optional<long long> resumed_end;
  Index frames_per_step = 1;  // crops per step, for the rate in the progress lines
  // Progress and validation lines, into the caller's stream (video-train's stderr); library
  // code never prints on its own (docs/style.md 3). nullptr: none (--quiet).
  std::ostream* console = nullptr;
};

// The test and held-out validations every validate_every iterations and at the end. Made
// at the run's start (a resumed run's test.csv and holdout.csv are trimmed to its checkpoint
// then, also those it no longer writes).
class VideoValidation final : public RunValidator {
 public:
  VideoValidation(VideoRunModel& model, const VideoScoredClips& scored,
                  const VideoRunOptions& options);
  // Held out: the checkpoint's validation again when it is a validation point (a multiple of
  // validate_every or the end the run was asked for before) missing from holdout.csv.
  void resume_at(long long iteration) override;
  void before_checkpoint(long long iteration, bool done) override;  // the test loss
  void after_step(long long iteration, bool done) override;         // held out
  bool stopped_early() const override { return false; }

 private:
  void validate_holdout(long long iteration);

  VideoRunModel& model_;
  const VideoScoredClips& scored_;
  VideoRunOptions options_;
  std::ofstream test_log_;
  std::optional<VideoHoldoutLog> holdout_;
};

// Runs `model` to its end on run_training (train/run_loop.h) with a VideoValidation: the
// logs (a resumed run's trimmed to its checkpoint first), a checkpoint every checkpoint_every
// iterations and at the end, the validations, and kCrops's progress lines.
void run_video_training(VideoRunModel& model, const VideoScoredClips& scored,
                        const VideoRunOptions& options, ProgressSink& progress);

}  // namespace erd::train
