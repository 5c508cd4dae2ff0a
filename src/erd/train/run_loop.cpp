#include "erd/train/run_loop.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <ostream>

#include "erd/core/dist.h"

namespace erd::train {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  }
  return buf;
}

namespace {

// The console line of step `r`, or nothing when this step has none; `steps` done in the
// `elapsed` seconds since the run (or its resumption) began.
void progress_line(const RunOptions& o, const RunStep& r, long long steps, double elapsed) {
  std::ostream& console = *o.console;
  char line[256];
  if (o.progress == ProgressStyle::kCrops) {
    if (r.iteration % 50 != 0) return;
    std::snprintf(line, sizeof line, "iter %lld/%lld  loss %.4g  |g| %.3g  %.2f crops/s\n",
                  r.iteration, o.iterations, r.loss, r.grad_norm,
                  static_cast<double>(steps * o.frames_per_step) / elapsed);
    console << line;
    return;
  }
  const double rate = static_cast<double>(steps) / elapsed;
  if (o.progress == ProgressStyle::kBar) {
    if (r.iteration % 500 != 0) return;
    std::snprintf(line, sizeof line, "iter %lld/%lld  loss %.4g  |g| %.3g  lr %.3g  %.3g it/s\n",
                  r.iteration, o.iterations, r.loss, r.grad_norm, r.lr, rate);
    console << line;
    return;
  }
  if (!o.tty && r.iteration % 10 != 0 && r.iteration != o.iterations) return;
  std::snprintf(line, sizeof line,
                "%siter %lld/%lld  loss %.4g  |g| %.3g  lr %.3g  noise %.3g  %.3g it/s  ETA %s%s",
                o.tty ? "\r" : "", r.iteration, o.iterations, r.loss, r.grad_norm, r.lr, r.noise,
                rate,
                format_duration(static_cast<double>(o.iterations - r.iteration) / rate).c_str(),
                o.tty ? "\033[K" : "\n");
  console << line << std::flush;
}

}  // namespace

void run_training(RunModel& model, RunValidator& validator, const RunOptions& o,
                  ProgressSink& progress) {
  const std::filesystem::path checkpoint = o.out / "checkpoint.safetensors";
  const bool lead = dist::rank() == 0;
  std::ofstream log = open_run_log(o.out, "log.csv", o.resumed, model.iteration(),
                                   o.log_noise ? "iteration,loss,grad_norm,lr,noise,seconds"
                                               : "iteration,loss,grad_norm,lr,seconds");
  if (o.resumed) validator.resume_at(model.iteration());

  const auto start = std::chrono::steady_clock::now();
  const long long first = model.iteration();
  const bool bar = o.progress != ProgressStyle::kLines;
  if (bar) progress.begin("iterations", o.iterations);
  while (!model.done() && !validator.stopped_early()) {
    const RunStep r = model.step();
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log << r.iteration << "," << r.loss << "," << r.grad_norm << "," << r.lr << ",";
    if (o.log_noise) log << r.noise << ",";
    log << elapsed << "\n";
    if (bar) progress.advance(r.iteration);
    if (o.console != nullptr) progress_line(o, r, r.iteration - first, elapsed);
    validator.before_checkpoint(r.iteration, model.done());
    if (lead && (r.iteration % o.checkpoint_every == 0 || model.done())) {
      log.flush();
      model.save_checkpoint(checkpoint);
    }
    // A snapshot past the checkpoint a killed run resumes from is written again, the same.
    if (lead && o.keep_every > 0 && r.iteration % o.keep_every == 0) {
      model.save_parameters(o.out / ("snapshot-" + std::to_string(r.iteration) + ".safetensors"),
                            r.iteration, kIterationSelected);
    }
    validator.after_step(r.iteration, model.done());
  }
  if (bar) progress.end();
  if (o.console == nullptr || o.progress == ProgressStyle::kCrops) return;
  if (!bar && o.tty) *o.console << "\n";
  // The ERD family's data-parallel runs report the time their allreduce took.
  if (!bar && dist::size() > 1 && model.iteration() > first) {
    const auto steps = static_cast<double>(model.iteration() - first);
    *o.console << "train: " << dist::size() << " ranks, allreduce "
               << 1000.0 * dist::allreduce_seconds() / steps << " ms per step\n";
  }
  *o.console << "train: done; " << checkpoint.string() << "\n";
}

void run_training(NetworkRunModel& model, const RunOptions& o, ProgressSink& progress) {
  namespace fs = std::filesystem;
  // holdout.csv opens before log.csv would have made the folder.
  if (dist::rank() == 0) fs::create_directories(o.out);
  RunValidation validation(
      o.validation, o.out, o.resumed ? std::optional<long long>(model.iteration()) : std::nullopt,
      [&model] { return model.validate(); },
      [&model](const fs::path& path, long long iteration) {
        model.save_parameters(path, iteration, kBestSelected);
      },
      o.console, o.tty);
  run_training(model, validation, o, progress);
}

}  // namespace erd::train
