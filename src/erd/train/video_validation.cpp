#include "erd/train/video_validation.h"

#include <charconv>
#include <cstdio>
#include <ostream>
#include <string>

#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/train/run_log.h"

namespace erd::train {

VideoHoldoutLog::VideoHoldoutLog(const std::filesystem::path& path, bool resume) {
  const bool fresh = !resume || !std::filesystem::exists(path);
  if (!fresh) read(path);
  out_.open(path, fresh ? std::ios::trunc : std::ios::app);
  ERD_CHECK(out_.good(), ErrorKind::kIo, path.string(), ": cannot open for writing");
  if (fresh) out_ << kHeader << "\n";
}

bool VideoHoldoutLog::improves(const ClipScore& s) const {
  return best_iteration_ < 0 || better_score(s, best_);
}

void VideoHoldoutLog::record(long long iteration, const ClipScore& s) {
  char row[96];
  std::snprintf(row, sizeof row, "%lld,%.17g,%.17g\n", iteration, s.loss, s.pck);
  out_ << row << std::flush;
  ERD_CHECK(out_.good(), ErrorKind::kIo, "holdout.csv: a write failed");
  note(iteration, s);
}

void VideoHoldoutLog::note(long long iteration, const ClipScore& s) {
  if (improves(s)) {
    best_ = s;
    best_iteration_ = iteration;
  }
  last_ = iteration;
}

void VideoHoldoutLog::read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  for (long long line_no = 1; std::getline(in, line); ++line_no) {
    if (line_no == 1) continue;  // the header
    const auto cells = split_commas(line);
    long long iteration = 0;
    ClipScore s;
    bool ok = cells.size() == 3;
    const auto parse = [&](const std::string& cell, auto& value) {
      const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      ok = ok && ec == std::errc() && end == cell.data() + cell.size();
    };
    if (ok) {
      parse(cells[0], iteration);
      parse(cells[1], s.loss);
      parse(cells[2], s.pck);
    }
    ERD_CHECK(ok, ErrorKind::kParse, path.string(), ":", line_no, ": expected ", kHeader,
              " (an iteration, a loss and a PCK), got '", line, "'");
    note(iteration, s);
  }
}

VideoValidation::VideoValidation(VideoRunModel& model, const VideoScoredClips& scored,
                                 const VideoRunOptions& options)
    : model_(model), scored_(scored), options_(options) {
  const bool resume = options_.resumed_end.has_value();
  const std::filesystem::path& out = options_.out;
  const long long resumed_at = model_.iteration();
  if (scored_.test)
    test_log_ = open_run_log(out, "test.csv", resume, resumed_at, "iteration,test_loss");
  else if (resume)
    trim_log(out / "test.csv", resumed_at);
  if (resume) trim_log(out / "holdout.csv", resumed_at);
  if (scored_.holdout) holdout_.emplace(out / "holdout.csv", resume);
}

void VideoValidation::resume_at(long long iteration) {
  if (holdout_ && options_.resumed_end && holdout_->last_iteration() < iteration &&
      (iteration % options_.validate_every == 0 || iteration == *options_.resumed_end))
    validate_holdout(iteration);
}

void VideoValidation::before_checkpoint(long long iteration, bool done) {
  if (!scored_.test || (iteration % options_.validate_every != 0 && !done)) return;
  const double loss = model_.score(*scored_.test).loss;
  test_log_ << iteration << "," << loss << "\n" << std::flush;
  if (options_.console)
    *options_.console << "test subject 5 loss at " << iteration << ": " << loss
                      << " (reported only)\n";
}

void VideoValidation::after_step(long long iteration, bool done) {
  if (holdout_ && (iteration % options_.validate_every == 0 || done)) validate_holdout(iteration);
}

void VideoValidation::validate_holdout(long long iteration) {
  const ClipScore s = model_.score(*scored_.holdout);
  if (holdout_->improves(s))
    model_.save_parameters(options_.out / "best.safetensors", iteration, "");
  holdout_->record(iteration, s);
  if (options_.console) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "held-out subject %d at %lld: loss %.4g, PCK@0.2 %.2f %%; best %.2f %% at %lld\n",
                  scored_.holdout_subject, iteration, s.loss, 100.0 * s.pck,
                  100.0 * holdout_->best().pck, holdout_->best_iteration());
    *options_.console << line;
  }
}

void run_video_training(VideoRunModel& model, const VideoScoredClips& scored,
                        const VideoRunOptions& o, ProgressSink& progress) {
  VideoValidation validation(model, scored, o);
  RunOptions run;
  run.out = o.out;
  run.iterations = model.iterations();
  run.checkpoint_every = o.checkpoint_every;
  run.resumed = o.resumed_end.has_value();
  run.progress = ProgressStyle::kCrops;
  run.frames_per_step = o.frames_per_step;
  run.console = o.console;
  run_training(model, validation, run, progress);
}

}  // namespace erd::train
