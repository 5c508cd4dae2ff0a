#include "erd/train/video_run_loop.h"

#include <charconv>
#include <chrono>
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

void run_video_training(VideoRunModel& model, const VideoScoredClips& scored,
                        const VideoRunOptions& o, ProgressSink& progress) {
  const bool resume = o.resumed_end.has_value();
  const std::filesystem::path& out = o.out;
  const long long resumed_at = model.iteration();
  // A resumed run cuts its logs to its checkpoint, also those it no longer writes.
  std::ofstream log =
      open_run_log(out, "log.csv", resume, resumed_at, "iteration,loss,grad_norm,lr,seconds");
  std::ofstream test_log;
  if (scored.test)
    test_log = open_run_log(out, "test.csv", resume, resumed_at, "iteration,test_loss");
  else if (resume)
    trim_log(out / "test.csv", resumed_at);
  if (resume) trim_log(out / "holdout.csv", resumed_at);
  std::optional<VideoHoldoutLog> holdout;
  if (scored.holdout) holdout.emplace(out / "holdout.csv", resume);
  std::ostream* console = o.console;
  const auto validate_test = [&](long long it) {
    const double loss = model.score(*scored.test).loss;
    test_log << it << "," << loss << "\n" << std::flush;
    if (console)
      *console << "test subject 5 loss at " << it << ": " << loss << " (reported only)\n";
  };
  const auto validate_holdout = [&](long long it) {
    const ClipScore s = model.score(*scored.holdout);
    if (holdout->improves(s)) model.save(out / "best.safetensors", it, false);
    holdout->record(it, s);
    if (console) {
      char line[200];
      std::snprintf(
          line, sizeof line,
          "held-out subject %d at %lld: loss %.4g, PCK@0.2 %.2f %%; best %.2f %% at %lld\n",
          scored.holdout_subject, it, s.loss, 100.0 * s.pck, 100.0 * holdout->best().pck,
          holdout->best_iteration());
      *console << line;
    }
  };
  if (holdout && resume && holdout->last_iteration() < resumed_at &&
      (resumed_at % o.validate_every == 0 || resumed_at == *o.resumed_end))
    validate_holdout(resumed_at);
  const auto start = std::chrono::steady_clock::now();
  const long long first = resumed_at, total = model.iterations();
  progress.begin("iterations", total);
  while (!model.done()) {
    const VideoRunStep r = model.step();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log << r.iteration << "," << r.loss << "," << r.grad_norm << "," << r.lr << "," << elapsed
        << "\n";
    progress.advance(r.iteration);
    if (console && r.iteration % 50 == 0) {
      char line[160];
      std::snprintf(line, sizeof line, "iter %lld/%lld  loss %.4g  |g| %.3g  %.2f crops/s\n",
                    r.iteration, total, r.loss, r.grad_norm,
                    static_cast<double>((r.iteration - first) * o.frames_per_step) / elapsed);
      *console << line;
    }
    const bool validation = r.iteration % o.validate_every == 0 || model.done();
    if (scored.test && validation) validate_test(r.iteration);
    if (r.iteration % o.checkpoint_every == 0 || model.done()) {
      log.flush();
      model.save(out / "checkpoint.safetensors", r.iteration, true);
    }
    if (holdout && validation) validate_holdout(r.iteration);
  }
  progress.end();
}

}  // namespace erd::train
