#include "erd/cli/cmd_dataset.h"

#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/train/corpus.h"

namespace erd::cli {

CLI::App* add_dataset(CLI::App& app, DatasetFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "dataset", "Make a folder of BVH or exp-map files into a data set for train, eval, predict");
  cmd->add_option("--in", f.inputs, "Folders (searched recursively) or files; repeatable")
      ->required();
  cmd->add_option("--out", f.out, "The data-set folder to create")->required();
  cmd->add_option("--fps", f.fps, "Frame rate of the data set (default: the first file's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--expmap-fps", f.expmap_fps, "Frame rate of exp-map text files")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--scale", f.scale, "Multiplies BVH offsets and positions (e.g. to mm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--test", f.test,
                  "Held-out files: globs on paths relative to --in, comma-separated or "
                  "repeated (e.g. '*_01.bvh')");
  return cmd;
}

int run_dataset(const DatasetFlags& f, bool quiet) {
  train::CorpusOptions o;
  for (const auto& in : f.inputs) o.inputs.emplace_back(in);
  o.out = f.out;
  o.fps = f.fps;
  o.expmap_fps = f.expmap_fps;
  o.scale = f.scale;
  for (const auto& t : f.test)
    for (const auto& g : split_commas(t)) o.test.push_back(g);
  StderrProgress progress(quiet);
  const train::CorpusSummary s = train::build_corpus(o, progress);
  if (!quiet) {
    std::cerr << "dataset: " << f.out << ": " << s.train_files << " training files ("
              << s.train_frames << " frames), " << s.test_files << " held out (" << s.test_frames
              << " frames), " << s.dims << " dims at " << s.fps << " fps\n";
    for (const auto& n : s.skipped) std::cerr << "dataset: skipped " << n << " (under 2 frames)\n";
  }
  return 0;
}

}  // namespace erd::cli
