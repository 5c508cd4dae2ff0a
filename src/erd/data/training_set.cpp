#include "erd/data/training_set.h"

#include "erd/core/error.h"

namespace erd::data {

TrainingSet build_training_set(const H36mDataset& dataset, const TrainingSetSpec& spec,
                               ProgressSink& progress) {
  TrainingSet out;
  std::vector<SequenceId> ids;
  for (const auto& id : H36mDataset::sequences(spec.subjects, spec.actions)) {
    if (dataset.has(id)) {
      ids.push_back(id);
    } else {
      out.missing.push_back(sequence_name(id));
    }
  }
  ERD_CHECK(!ids.empty(), ErrorKind::kNotFound,
            "no training files for these subjects and actions in ", dataset.root().string());
  std::vector<Motion> raw = dataset.load_all(ids, progress);
  if (spec.drop_test_duplicates) {
    std::vector<SequenceId> test_ids;
    for (const auto& id : H36mDataset::sequences({kTestSubject}, spec.actions)) {
      if (dataset.has(id)) test_ids.push_back(id);
    }
    NullProgress quiet;
    const auto dups = find_duplicates(raw, dataset.load_all(test_ids, quiet));
    for (auto it = dups.rbegin(); it != dups.rend(); ++it) {
      out.excluded.insert(out.excluded.begin(), raw[*it].name);
      raw.erase(raw.begin() + static_cast<std::ptrdiff_t>(*it));
    }
  }
  ERD_CHECK(!raw.empty(), ErrorKind::kNotFound,
            "no training files left after excluding test duplicates");
  std::vector<const Frames*> frames;
  for (const auto& m : raw) {
    frames.push_back(&m.frames);
    out.raw_frames += m.frames.rows();
  }
  out.norm = compute_norm_stats(frames);
  for (const auto& m : raw) {
    for (Index phase = 0; phase < (spec.both_phases ? 2 : 1); ++phase) {
      Motion s = subsample(m, 2, phase);
      out.stream_names.push_back(s.name);
      out.streams.push_back(std::move(s.frames));
    }
  }
  return out;
}

std::vector<Frames> normalized_streams(const TrainingSet& set) {
  std::vector<Frames> out;
  out.reserve(set.streams.size());
  for (const auto& s : set.streams) out.push_back(normalize(s, set.norm));
  return out;
}

}  // namespace erd::data
