#include "erd/cli/cmd_info.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/data/normalization.h"
#include "erd/data/test_windows.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/zoo/predictors.h"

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

// 17348054 -> "17,348,054".
std::string thousands(std::int64_t n) {
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3)
    digits.insert(static_cast<std::size_t>(i), ",");
  return digits;
}

// Every erd file keeps its statistics under norm.* and its optimiser buffers under optim.*;
// all other tensors are the model's own values (weights; a GPDM's latents and kernel). A file
// with erd.train_state (a GPDM: gpdm.fit_state) is one that training can resume.
int run_model_info(const std::string& path) {
  const io::Safetensors st = io::read_safetensors(path);
  const std::optional<std::string> kind = st.meta("erd.model");
  ERD_CHECK(kind.has_value(), ErrorKind::kInvalidArgument, path,
            ": not an erd model file (no erd.model in its metadata)");
  std::int64_t values = 0, optimiser = 0;
  std::size_t value_tensors = 0;
  std::map<std::string, std::int64_t> by_dtype;
  for (const auto& t : st.tensors) {
    if (t.name.starts_with("norm.")) continue;
    if (t.name.starts_with("optim.")) {
      optimiser += t.numel();
      continue;
    }
    values += t.numel();
    ++value_tensors;
    by_dtype[std::string(io::dtype_name(t.dtype))] += t.numel();
  }
  std::string storage;
  for (const auto& [dtype, n] : by_dtype)
    storage += (storage.empty() ? "" : ", ") + dtype + " " + thousands(n);
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  std::cout << "file: " << path << " (" << thousands(bytes) << " bytes)\n"
            << "model: " << *kind << "\n"
            << "values: " << thousands(values) << " in " << value_tensors << " tensors (" << storage
            << ")\n"
            << "normalisation statistics: " << (st.find("norm.mean") ? "yes" : "none") << "\n"
            << "training state: "
            << (st.meta("erd.train_state") || st.find("gpdm.fit_state")
                    ? "yes (erd train --resume continues it)" +
                          (optimiser > 0 ? ", optimiser buffers " + thousands(optimiser) + " values"
                                         : std::string())
                    : std::string("none (a shipped model: erd train --resume cannot continue it)"))
            << "\n";
  // The networks and the CRBM record their actions in erd.provenance; a GPDM names its
  // training sequences.
  std::vector<std::string> actions;
  if (const auto prov = st.meta("erd.provenance")) {
    actions = zoo::trained_actions(*prov, path);
  } else if (const auto seqs = st.meta("erd.sequences")) {
    const io::JsonValue parsed = io::parse_json(*seqs, path + " (erd.sequences)");
    std::vector<std::string> names;
    for (const auto& n : parsed.as_array())
      if (n.is_string()) names.push_back(n.as_string());
    actions = zoo::actions_of_sequences(names);
  }
  if (!actions.empty()) std::cout << "trained on: " << join_commas(actions) << "\n";
  for (const auto& [key, value] : st.metadata) {
    if (key.starts_with("erd.") && key != "erd.model")
      std::cout << key.substr(4) << ": " << value << "\n";
  }
  // What the parameters were selected on: files trained since --validate-on say so in their
  // provenance (validated_on, selected, printed above); a shipped model's record beside it
  // (models/<name>.json) says so in words, for the files from before.
  const std::filesystem::path record = std::filesystem::path(path).replace_extension(".json");
  if (std::filesystem::is_regular_file(record)) {
    std::ifstream in(record, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const io::JsonValue r = io::parse_json(text, record.string());
    if (const io::JsonValue* sel = r.is_object() ? r.find("model_selection") : nullptr;
        sel != nullptr && sel->is_string())
      std::cout << "model selection (" << record.string() << "): " << sel->as_string() << "\n";
  }
  return 0;
}

}  // namespace

CLI::App* add_info(CLI::App& app, InfoFlags& flags) {
  CLI::App* cmd =
      app.add_subcommand("info", "Show what the Human3.6M data set holds and what is missing");
  add_data_flags(*cmd, flags.data);
  cmd->add_option("--model", flags.model,
                  "Describe this model or checkpoint file (*.safetensors) instead of the data");
  return cmd;
}

int run_info(const InfoFlags& flags, bool quiet) {
  if (flags.model) return run_model_info(*flags.model);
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
