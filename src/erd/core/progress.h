// File: core/progress.h
//
// How library code reports progress without printing: long operations take a
// ProgressSink&, and the CLI implements it (a bar on stderr, nothing with --quiet).
// Calls may come from worker threads; implementations must be thread-safe.
#pragma once

#include <string_view>

#include "erd/core/types.h"

namespace erd {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // A new phase of `total` units begins (e.g. "reading", 189 files).
  virtual void begin(std::string_view what, Index total) = 0;
  // `done` units of the current phase are complete.
  virtual void advance(Index done) = 0;
  virtual void end() = 0;
};

// The sink for callers that do not want progress (tests, benchmarks).
class NullProgress final : public ProgressSink {
 public:
  void begin(std::string_view, Index) override {}
  void advance(Index) override {}
  void end() override {}
};

}  // namespace erd
