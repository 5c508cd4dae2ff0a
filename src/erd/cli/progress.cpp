#include "erd/cli/progress.h"

#include <unistd.h>

#include <cstdio>

namespace erd::cli {

StderrProgress::StderrProgress(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}

void StderrProgress::begin(std::string_view what, Index total) {
  std::lock_guard lock(mutex_);
  what_ = what;
  total_ = total;
  done_ = 0;
  start_ = last_draw_ = std::chrono::steady_clock::now();
  if (!quiet_ && tty_) draw(0);
}

void StderrProgress::advance(Index done) {
  std::lock_guard lock(mutex_);
  done_ = std::max(done_, done);
  const auto now = std::chrono::steady_clock::now();
  // Redraw at most ~20 times a second: a terminal is slower than a parser.
  if (!quiet_ && tty_ && (now - last_draw_ > std::chrono::milliseconds(50) || done_ == total_)) {
    last_draw_ = now;
    draw(done_);
  }
}

void StderrProgress::end() {
  std::lock_guard lock(mutex_);
  if (quiet_) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s: %td/%td done in %.2f s\n", tty_ ? "\r\033[K" : "", what_.c_str(),
               done_, total_, s);
}

void StderrProgress::draw(Index done) {
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? static_cast<int>(kWidth * done / total_) : 0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r\033[K%s [%s] %td/%td", what_.c_str(), bar.c_str(), done, total_);
  std::fflush(stderr);
}

}  // namespace erd::cli
