// File: cli/cmd_dataset.h
//
// `erd dataset`: makes a folder of BVH (or exp-map text) files into a motion store that
// `erd train --store`, `erd eval --store` and `erd predict` read lazily (train/corpus.h,
// io/motion_store.h). The files are read once; training never reparses them.
//
//   erd dataset --in ~/mocap/cmu --out runs/cmu.store --fps 30 --test '*_01.bvh'
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace erd::cli {

struct DatasetFlags {
  std::vector<std::string> inputs;
  std::string out;
  double fps = 0.0;
  double expmap_fps = 50.0;
  double scale = 1.0;
  std::vector<std::string> test;
};

CLI::App* add_dataset(CLI::App& app, DatasetFlags& flags);
int run_dataset(const DatasetFlags& flags, bool quiet);

}  // namespace erd::cli
