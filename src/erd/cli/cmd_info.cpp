#include "erd/cli/cmd_info.h"

#include <iostream>

#include "erd/cli/progress.h"
#include "erd/data/h36m.h"
#include "erd/data/normalization.h"
#include "erd/data/test_windows.h"

namespace erd::cli {
namespace {

std::string ranges(const std::vector<Index>& dims) {
  std::string out;
  for (std::size_t i = 0; i < dims.size();) {
    std::size_t j = i;
    while (j + 1 < dims.size() && dims[j + 1] == dims[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(dims[i]) +
           (j > i ? "-" + std::to_string(dims[j]) : "");
    i = j + 1;
  }
  return out;
}

}  // namespace

CLI::App* add_info(CLI::App& app, InfoFlags& flags) {
  CLI::App* cmd =
      app.add_subcommand("info", "Show what the Human3.6M data set holds and what is missing");
  add_data_flags(*cmd, flags.data);
  return cmd;
}

int run_info(const InfoFlags& flags, bool quiet) {
  const auto dir = data::resolve_data_dir(flags.data.data);
  const data::H36mDataset dataset(dir);
  const std::vector<std::string> actions = data::parse_actions("all");
  const std::vector<int> subjects(data::kH36mSubjects.begin(), data::kH36mSubjects.end());
  const auto all = data::H36mDataset::sequences(subjects, actions);
  std::vector<data::SequenceId> present;
  for (const auto& id : all) {
    if (dataset.has(id)) present.push_back(id);
  }
  StderrProgress progress(quiet);
  const std::vector<data::Motion> motions = dataset.load_all(present, progress);

  std::cout << "data: " << dir.string() << "\n\n";
  std::cout << "| subject | files | of | frames (50 fps) |\n|---|---:|---:|---:|\n";
  Index total_files = 0;
  Index total_frames = 0;
  for (int s : subjects) {
    Index files = 0;
    Index frames = 0;
    for (std::size_t i = 0; i < present.size(); ++i) {
      if (present[i].subject != s) continue;
      ++files;
      frames += motions[i].frames.rows();
    }
    total_files += files;
    total_frames += frames;
    std::cout << "| S" << s << " | " << files << " | " << 2 * actions.size() << " | " << frames
              << " |\n";
  }
  std::cout << "| all | " << total_files << " | " << all.size() << " | " << total_frames
            << " |\n\n";

  const auto missing = dataset.missing(all);
  std::cout << "missing files (" << missing.size() << "):";
  for (const auto& id : missing) std::cout << " " << data::sequence_name(id);
  std::cout << "\n\n";

  std::cout << "standard test (subject 5, both sub-actions needed):\n";
  for (const auto& a : actions) {
    const data::SequenceId s1{data::kTestSubject, a, 1};
    const data::SequenceId s2{data::kTestSubject, a, 2};
    std::cout << "  " << a << ": ";
    if (!dataset.has(s1) || !dataset.has(s2)) {
      std::cout << "not testable (missing";
      if (!dataset.has(s1)) std::cout << " " << data::sequence_name(s1);
      if (!dataset.has(s2)) std::cout << " " << data::sequence_name(s2);
      std::cout << ")\n";
      continue;
    }
    Index t[2] = {0, 0};
    for (std::size_t i = 0; i < present.size(); ++i) {
      if (present[i].subject == data::kTestSubject && present[i].action == a) {
        t[present[i].subaction - 1] = (motions[i].frames.rows() + 1) / 2;
      }
    }
    std::cout << "windows";
    for (const auto& w : data::srnn_test_windows(t[0], t[1])) std::cout << " " << w.start;
    std::cout << " (25 fps lengths " << t[0] << ", " << t[1] << ")\n";
  }

  std::vector<data::Motion> test_motions;
  std::vector<data::Motion> other_motions;
  for (std::size_t i = 0; i < present.size(); ++i) {
    (present[i].subject == data::kTestSubject ? test_motions : other_motions).push_back(motions[i]);
  }
  std::cout << "\nfiles of other subjects identical to a subject-5 test file:";
  const auto dups = data::find_duplicates(other_motions, test_motions);
  for (std::size_t i : dups) std::cout << " " << other_motions[i].name;
  std::cout << (dups.empty() ? " none\n" : "\n");

  std::vector<const Frames*> train;
  const auto split = data::standard_split();
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (std::find(split.train.begin(), split.train.end(), present[i].subject) !=
        split.train.end()) {
      train.push_back(&motions[i].frames);
    }
  }
  if (!train.empty()) {
    const auto stats = data::compute_norm_stats(train);
    Index frames = 0;
    for (const Frames* f : train) frames += f->rows();
    std::cout << "\nnormalisation (training subjects 1, 6, 7, 8, 9, 11, all actions, " << frames
              << " raw frames): " << stats.used.size() << " used dims (" << ranges(stats.used)
              << "), " << stats.ignored.size() << " ignored (std < 1e-4: " << ranges(stats.ignored)
              << ")\n";
  }
  return 0;
}

}  // namespace erd::cli
