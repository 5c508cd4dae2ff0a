// File: train/video_run_loop.h
//
// The loop of a video-train run (the per-frame detector and the video ERD alike; ERD paper
// section 3.2, docs/spec/video.md 1.3, 4.6): Adam steps logged in log.csv, the test subject's
// loss in test.csv (Figure 3, reported only, never selecting a model), checkpoints, and the
// validation on a held-out training subject (docs/spec/validation.md) logged in holdout.csv,
// whose best PCK@0.2 is kept as best.safetensors. What is particular to a task (its trainer,
// its model files) comes in through VideoRunModel.
//
// A validation's best.safetensors is written before its row reaches holdout.csv, and both
// right after the checkpoint of the same iteration (validations fall on checkpoints): a run
// killed between them resumes from that checkpoint, finds no row for it and validates it
// again (the same parameters, the same numbers), so the log and the file agree.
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

// One step as log.csv records it.
struct VideoRunStep {
  long long iteration = 0;  // steps done after this one
  double loss = 0.0, grad_norm = 0.0, lr = 0.0;
};

// A trainer and its model files, as the loop drives them.
class VideoRunModel {
 public:
  virtual ~VideoRunModel() = default;
  virtual long long iteration() const = 0;   // steps done
  virtual long long iterations() const = 0;  // the run's length
  virtual bool done() const = 0;
  virtual VideoRunStep step() = 0;
  virtual ClipScore score(const VideoClipSet& set) = 0;
  // A checkpoint (with_state: the trainer's state too, which a resumed run continues from) or
  // the best model file (without).
  virtual void save(const std::filesystem::path& path, long long iteration, bool with_state) = 0;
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
  VideoRunStep step() override {
    const auto r = trainer_.step();
    return {r.iteration, r.loss, r.grad_norm, r.lr};
  }
  ClipScore score(const VideoClipSet& set) override { return trainer_.score(set); }
  void save(const std::filesystem::path& path, long long iteration, bool with_state) override {
    save_(path, iteration, with_state);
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

// Runs `model` to its end: the logs (a resumed run's trimmed to its checkpoint first), a
// checkpoint every checkpoint_every iterations and at the end, the test and held-out
// validations every validate_every and at the end. A resumed run whose checkpoint's
// validation did not reach holdout.csv does it again before its first step.
void run_video_training(VideoRunModel& model, const VideoScoredClips& scored,
                        const VideoRunOptions& options, ProgressSink& progress);

}  // namespace erd::train
