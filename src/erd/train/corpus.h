// File: train/corpus.h
//
// A folder of motion files made into a motion store (io/motion_store.h) that `erd train`,
// `erd eval` and `erd predict` use as they use Human3.6M. Files are found recursively and
// taken in sorted order of their relative paths:
//   *.bvh (any skeleton, io/bvh.h): converted to the shared motion representation
//     (io/bvh_motion.h: exp maps of every node in its parent's frame plus root increments)
//     and resampled to `fps` (default: the first file's rate). Every file must have the
//     skeleton of the first (the same node names and parents); the store keeps the first
//     file's hierarchy and offsets, so predictions can be written back as BVH of it.
//   *.txt, *.txt.zst (exp-map text, data/expmap_reader.h, Human3.6M layout of any joint
//     count): taken at `expmap_fps` and thinned by an integer step to `fps`.
// A file whose relative path matches one of `test` (fnmatch globs, e.g. "*_01.bvh" or
// "subject5/*") is held out; the statistics are those of the training files. One file is in
// memory at a time. Constant dims stay in the store and are dropped by its statistics
// (std < 1e-4), as on Human3.6M.
//
//   train::CorpusOptions o;  o.inputs = {"cmu/"};  o.out = "runs/cmu.store";  o.fps = 30;
//   const train::CorpusSummary s = train::build_corpus(o, progress);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "erd/core/progress.h"

namespace erd::train {

struct CorpusOptions {
  std::vector<std::filesystem::path> inputs;  // folders (searched recursively) or files
  std::filesystem::path out;                  // the store folder to create
  double fps = 0.0;                           // 0: the first file's (BVH) or expmap_fps
  double expmap_fps = 50.0;                   // the rate of exp-map text files
  double scale = 1.0;                         // BVH offsets and positions are multiplied by it
  std::vector<std::string> test;              // globs on relative paths of held-out files
};

struct CorpusSummary {
  Index train_files = 0, test_files = 0;
  Index train_frames = 0, test_frames = 0;
  Index dims = 0;
  double fps = 0.0;
  std::vector<std::string> skipped;  // files too short to hold one frame after resampling
};

CorpusSummary build_corpus(const CorpusOptions& options, ProgressSink& progress);

}  // namespace erd::train
