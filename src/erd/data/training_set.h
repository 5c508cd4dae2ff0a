// File: data/training_set.h
//
// The training data of a model or data-driven baseline: the files of the training subjects
// for the chosen actions (missing files skipped and listed), without the files that are
// identical to a subject-5 test file (known_test_duplicates), the normalisation statistics
// over all their raw 50 fps frames (docs/spec/protocol.md 1.5), and their 25 fps streams: the even
// frames, and the odd frames as separate sequences when both phases are asked for (SRNN
// trains on both, docs/spec/protocol.md 1.3).
//
// With holdout_frames > 0 the last holdout_frames 25 fps frames of every training file (the
// same instants in both phases) are held out: they are neither trained on nor counted in
// the statistics, and serve as validation data that is not the test subject (model
// selection on the subject-5 test windows would be selection on the test). SRNN's own
// validation split holds out subject 11 instead; here that would take a third of the
// smoking data (subjects 7 and 9 have no smoking files), so the tails of all subjects are
// held out.
//
// With holdout_subject > 0 that training subject is held out whole instead: its files are
// neither trained on nor counted in the statistics, and all their frames (both phases) are
// the validation data. Unlike the tails, this validates on a posture the network has never
// seen, as the test subject's is (docs/experiments/erd_posture_pull.md).
#pragma once

#include <string>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/normalization.h"

namespace erd::data {

struct TrainingSetSpec {
  std::vector<int> subjects = standard_split().train;
  std::vector<std::string> actions = {"walking", "eating", "smoking"};
  bool both_phases = true;
  bool drop_test_duplicates = true;
  Index holdout_frames = 0;  // 25 fps frames held out at the end of every file
  int holdout_subject = 0;   // a training subject held out whole (0: none)
};

// The held-out tail of one training stream: raw 99 dims at 25 fps.
struct HeldOut {
  std::string action;
  std::string name;  // "S1/walking_1 (even)"
  Frames frames;
};

struct TrainingSet {
  NormStats norm;
  std::vector<Frames> streams;            // 25 fps, raw 99 dims
  std::vector<std::string> stream_names;  // "S1/walking_1 (even)", ...
  std::vector<std::string> missing;       // training files not in the data set
  std::vector<std::string> excluded;      // training files identical to a test file
  std::vector<HeldOut> holdout;           // per stream, when anything is held out
  Index raw_frames = 0;                   // 50 fps frames trained on
};

TrainingSet build_training_set(const H36mDataset& dataset, const TrainingSetSpec& spec,
                               ProgressSink& progress);

// The streams normalised and cut to the used dims, as the networks see them.
std::vector<Frames> normalized_streams(const TrainingSet& set);

}  // namespace erd::data
