// File: core/parallel.h
//
// The thread count of the process, set once at start-up (`--threads`, default: all cores),
// and a parallel loop over independent work items. Items are handed out dynamically, but
// every item writes only its own output, so results never depend on the schedule.
//
//   core::set_threads(2);
//   core::parallel_for(files.size(), [&](Index i) { frames[i] = read(files[i]); });
#pragma once

#include <functional>

#include "erd/core/types.h"

namespace erd::core {

void set_threads(int n);  // n <= 0 means "all hardware threads"
int threads();

// Runs fn(i) for i in [0, n) on up to threads() threads. The first exception thrown by an
// item is rethrown on the calling thread after all threads have stopped; remaining items
// are skipped.
void parallel_for(Index n, const std::function<void(Index)>& fn);

}  // namespace erd::core
