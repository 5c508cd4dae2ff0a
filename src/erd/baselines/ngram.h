// File: baselines/ngram.h
//
// The nearest-neighbour N-gram baseline of the ERD paper (section 4; docs/spec/baselines.md 3): the
// last N = 6 observed frames are compared, by Euclidean distance on the un-normalised joint
// exp-map angles, with every 6-frame window of the training sequences, and the frames that
// follow the best window are copied as the prediction, all dims unchanged, with no blending
// (the paper remarks on the visible jump at the junction). Matching happens once.
//
// Decisions not fixed by the paper (docs/spec/baselines.md 3): the features are dims 6..98 that
// vary in the training set (root translation and rotation left out); a window is a candidate only
// if the whole continuation lies inside its sequence; ties keep the first window in sequence order,
// then start order.
//
//   NGram ngram(train_sequences_25fps, ngram_feature_dims(stats));
//   Frames future = ngram.predict(observed, 100);
#pragma once

#include <vector>

#include "erd/core/frames.h"
#include "erd/data/normalization.h"

namespace erd::baselines {

struct NGramConfig {
  Index window = 6;  // N of the paper: the length of the compared window
};

// Dims >= 6 (past the root translation and rotation) that the statistics mark as used.
std::vector<Index> ngram_feature_dims(const data::NormStats& stats);

class NGram {
 public:
  // sequences: training sequences, each [T_k, D], at the prediction frame rate.
  NGram(std::vector<Frames> sequences, std::vector<Index> feature_dims, NGramConfig config = {});

  struct Match {
    Index sequence;   // index into the training sequences
    Index start;      // first frame of the matching window
    double distance;  // Euclidean norm of the stacked window difference
  };
  // The best window among those followed by at least n_future frames.
  Match match(const Frames& observed, Index n_future) const;
  Frames predict(const Frames& observed, Index n_future) const;

  Index windows() const;  // candidate windows for a continuation of 0 frames
  const NGramConfig& config() const { return config_; }

 private:
  NGramConfig config_;
  std::vector<Frames> sequences_;
  std::vector<Index> feature_dims_;
  std::vector<Index> offset_;    // first row of sequence k in features_
  std::vector<float> features_;  // [sum T_k, F], the feature dims of every frame
};

}  // namespace erd::baselines
