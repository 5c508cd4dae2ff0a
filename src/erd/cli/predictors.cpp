#include "erd/cli/predictors.h"

#include <algorithm>
#include <memory>

#include "erd/baselines/constant_velocity.h"
#include "erd/baselines/ngram.h"
#include "erd/baselines/zero_velocity.h"
#include "erd/core/error.h"
#include "erd/data/normalization.h"

namespace erd::cli {
namespace {

// The 6-gram's database (baselines.md 3 and 5): training subjects of the standard split,
// both 25 fps phases of every file as separate sequences, un-normalised; features are the
// joint dims that vary over the raw training frames.
MadePredictor make_ngram(const data::H36mDataset& dataset, const PredictorOptions& options,
                         ProgressSink& progress) {
  std::vector<std::string> actions;
  if (options.ngram_train == "paper") {
    actions.assign(data::kErdPaperActions.begin(), data::kErdPaperActions.end());
  } else if (options.ngram_train == "all") {
    actions = data::parse_actions("all");
  } else {
    throw Error(ErrorKind::kInvalidArgument,
                "--ngram-train: expected \"paper\" (walking, eating, smoking) or \"all\", got \"" +
                    options.ngram_train + "\"");
  }
  auto ids = data::H36mDataset::sequences(data::standard_split().train, actions);
  // Training files missing from the data set are skipped (they are listed by `erd info`).
  std::erase_if(ids, [&](const data::SequenceId& id) { return !dataset.has(id); });
  ERD_CHECK(!ids.empty(), ErrorKind::kNotFound, "6-gram: no training files found in ",
            dataset.root().string());
  std::vector<data::Motion> raw = dataset.load_all(ids, progress);
  std::vector<std::string> notes;
  if (!options.keep_test_duplicates) {
    auto test_ids = data::H36mDataset::sequences({data::kTestSubject}, actions);
    std::erase_if(test_ids, [&](const data::SequenceId& id) { return !dataset.has(id); });
    NullProgress quiet;
    const auto dups = data::find_duplicates(raw, dataset.load_all(test_ids, quiet));
    std::string names;
    for (auto it = dups.rbegin(); it != dups.rend(); ++it) {
      names = raw[*it].name + (names.empty() ? "" : ", ") + names;
      raw.erase(raw.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    if (!names.empty()) {
      notes.push_back(
          "6-gram: training files identical to subject-5 test files were left out of the "
          "database: " +
          names + " (--keep-test-duplicates keeps them)");
    }
  }
  std::vector<const Frames*> raw_frames;
  for (const auto& m : raw) raw_frames.push_back(&m.frames);
  const data::NormStats stats = data::compute_norm_stats(raw_frames);
  std::vector<Frames> sequences;
  for (const auto& m : raw) {
    for (Index phase = 0; phase < 2; ++phase)
      sequences.push_back(data::subsample(m, 2, phase).frames);
  }
  auto ngram =
      std::make_shared<baselines::NGram>(std::move(sequences), baselines::ngram_feature_dims(stats),
                                         baselines::NGramConfig{options.ngram_window});
  return {[ngram](const Frames& observed, Index n_future) {
            return ngram->predict(observed, n_future);
          },
          std::move(notes)};
}

}  // namespace

std::vector<std::string> predictor_names() {
  return {"zero-velocity", "constant-velocity", "6-gram"};
}

std::vector<std::string> parse_models(std::string_view list) {
  const auto names = predictor_names();
  if (list == "all") return names;
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name(list.substr(start, comma - start));
    ERD_CHECK(std::find(names.begin(), names.end(), name) != names.end(),
              ErrorKind::kInvalidArgument, "unknown model \"", name,
              "\"; expected \"all\" or a comma-separated list of: zero-velocity, "
              "constant-velocity, 6-gram");
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
    start = comma + 1;
  }
  return out;
}

MadePredictor make_predictor(std::string_view name, const data::H36mDataset& dataset,
                             const PredictorOptions& options, ProgressSink& progress) {
  if (name == "zero-velocity") return {baselines::zero_velocity_predict, {}};
  if (name == "constant-velocity") return {baselines::constant_velocity_predict, {}};
  if (name == "6-gram") return make_ngram(dataset, options, progress);
  throw Error(ErrorKind::kInvalidArgument, "unknown model \"" + std::string(name) + "\"");
}

}  // namespace erd::cli
