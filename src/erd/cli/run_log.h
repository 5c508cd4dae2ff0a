// File: cli/run_log.h
//
// The CSV logs of a run folder (log.csv, validation.csv) when a killed run resumes: rows
// logged after its last checkpoint would be logged again, and a row cut by the kill would
// break the CSV, so they are trimmed to the checkpoint first.
//
// holdout.csv is the log of early stopping on held-out data (erd train --holdout): every
// validation's errors at the six standard horizons, one row per action, written with 17
// significant digits so that a resumed run reads back exactly the scores it had computed.
// It lives here, not in train/, because it joins the two halves that only the CLI may join
// (docs/style.md 1): the trainer's run folder and eval's per-action results.
#pragma once

#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "erd/eval/protocol.h"

namespace erd::cli {

// Keeps the header and the complete rows whose first cell is at most `last`; rewrites the
// file atomically. A missing file is left missing.
void trim_log(const std::filesystem::path& path, long long last);

// Early stopping: the score of a validation is the mean over its actions of their mean error
// at the six standard horizons (each action counts once, whatever its number of windows);
// the lowest score so far is the best, and with patience > 0 training stops once `patience`
// iterations have passed without a lower one.
class HoldoutLog {
 public:
  // A resumed run (resume_at: its checkpoint's iteration) reads back the rows of `path` up
  // to that iteration; a new one starts the file. Only the `write`r (MPI rank 0) appends;
  // the other ranks keep the same state to stop at the same iteration.
  HoldoutLog(const std::filesystem::path& path, std::optional<long long> resume_at,
             long long patience, bool write);
  // One validation: the errors at the six standard horizons of each testable action, and
  // their score.
  struct Validation {
    std::vector<std::string> actions;
    std::vector<std::vector<double>> errors;
    double score = 0.0;
  };
  static Validation measure(const std::vector<eval::ActionResult>& results);
  static double score(const std::vector<std::vector<double>>& horizon_errors);
  // Whether a validation of this score would be the best so far (ties keep the earlier).
  bool improves(double s) const { return s < best_score_; }
  // Logs one validation (its rows reach the disk before this returns).
  void record(long long iteration, const Validation& validation);
  long long last_iteration() const { return last_; }
  bool stop() const { return patience_ > 0 && last_ >= 0 && last_ - best_iteration_ >= patience_; }
  long long best_iteration() const { return best_iteration_; }
  double best_score() const { return best_score_; }
  double last_score() const { return last_score_; }

 private:
  void note(long long iteration, double score);

  std::ofstream out_;
  long long patience_;
  long long best_iteration_ = -1, last_ = -1;
  double best_score_ = std::numeric_limits<double>::infinity();
  double last_score_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace erd::cli
