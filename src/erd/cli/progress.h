// File: cli/progress.h
//
// The CLI's ProgressSink: on a terminal, a bar redrawn in place on stderr; otherwise one
// line when a phase ends (so logs stay short); nothing with --quiet. Thread-safe.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

#include "erd/core/progress.h"

namespace erd::cli {

class StderrProgress final : public ProgressSink {
 public:
  explicit StderrProgress(bool quiet);
  void begin(std::string_view what, Index total) override;
  void advance(Index done) override;
  void end() override;

 private:
  void draw(Index done);

  bool quiet_;
  bool tty_;
  std::mutex mutex_;
  std::string what_;
  Index total_ = 0;
  Index done_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace erd::cli
