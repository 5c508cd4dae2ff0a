// File: train/gpdm_training.h
//
// The GPDM baseline on Human3.6M: its training subset and its model file.
//
// The subset (docs/spec/baselines.md 2.11): the GPDM's cost is cubic in the number of frames, so
// the ERD paper trained it on walking only, and we fit one contiguous block of `frames` frames
// (default 100, 4 s at 25 fps, several gait cycles) from each even-phase 25 fps walking stream of
// the training subjects (S1, S6, S7, S8, S9, S11, sub-actions 1 and 2), starting at frame `start`
// (default 16); each block is its own sequence, so N = 12 x 100 = 1200. Blocks are cropped, never
// thinned in time (that would change the dynamics' time step). The model sees the raw
// (un-normalised) dims whose std over those frames is >= 1e-4; the other dims are predicted as
// their training mean.
//
// The file is safetensors, F64: the centred data, latents, hyperparameters and scales, the
// mean, the sequence starts, norm.* (which dims), and the fit state (outer iteration, cycle
// budget, last value, settled), so the checkpoint is also the model and a killed fit resumes
// exactly.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "erd/baselines/gpdm.h"
#include "erd/core/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/normalization.h"
#include "erd/io/safetensors.h"

namespace erd::train {

struct GpdmSubsetSpec {
  std::vector<std::string> actions = {"walking"};
  Index frames = 100;  // per sequence
  Index start = 16;    // first frame of the block in each even-phase stream
};

struct GpdmSubset {
  std::vector<Frames> sequences;     // used dims only
  std::vector<std::string> names;    // "S1/walking_1 (even) [16, 116)"
  data::NormStats norm;              // mean/std over the subset; used = varying dims
  std::vector<std::string> missing;  // training files not in the data set
};

GpdmSubset build_gpdm_subset(const data::H36mDataset& dataset, const GpdmSubsetSpec& spec,
                             ProgressSink& progress);

struct GpdmFile {
  std::unique_ptr<baselines::Gpdm> model;
  baselines::GpdmFitState fit;
  data::NormStats norm;
  std::vector<std::string> sequence_names;
};

void save_gpdm(const std::filesystem::path& path, const baselines::Gpdm& model,
               const baselines::GpdmFitState& fit, const data::NormStats& norm,
               const std::vector<std::string>& sequence_names);
GpdmFile load_gpdm(const std::filesystem::path& path);
// The same from a file already parsed (the fuzzer, tools); `source` names it in errors.
GpdmFile load_gpdm(const io::Safetensors& st, const std::string& source);

// A 99-dim continuation of 99-dim observed frames: the used dims through the GPDM, the
// others at their training mean.
Frames gpdm_predict_frames(const GpdmFile& gpdm, const Frames& observed, Index n_future,
                           baselines::GpdmConditioning mode);

}  // namespace erd::train
