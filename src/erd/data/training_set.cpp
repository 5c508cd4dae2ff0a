#include "erd/data/training_set.h"

#include <algorithm>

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
  ERD_CHECK(spec.holdout_frames >= 0, ErrorKind::kInvalidArgument,
            "training set: holdout_frames must be >= 0, got ", spec.holdout_frames);
  ERD_CHECK(spec.holdout_subject == 0 || spec.holdout_frames == 0, ErrorKind::kInvalidArgument,
            "training set: hold out the tails of every file or a whole subject, not both");
  ERD_CHECK(spec.holdout_subject == 0 || std::find(spec.subjects.begin(), spec.subjects.end(),
                                                   spec.holdout_subject) != spec.subjects.end(),
            ErrorKind::kInvalidArgument, "training set: subject ", spec.holdout_subject,
            " is not a training subject");
  if (spec.drop_test_duplicates) {
    const auto& dups = known_test_duplicates();
    std::erase_if(ids, [&](const SequenceId& id) {
      const bool dup = std::find(dups.begin(), dups.end(), id) != dups.end();
      if (dup) out.excluded.push_back(sequence_name(id));
      return dup;
    });
  }
  std::vector<Motion> raw = dataset.load_all(ids, progress);
  // A held-out subject's files are the held-out data whole (the cut at frame 0 below).
  std::vector<Motion> tails;
  std::vector<SequenceId> tail_ids;
  for (std::size_t i = 0; spec.holdout_subject > 0 && i < raw.size();) {
    if (ids[i].subject != spec.holdout_subject) {
      ++i;
      continue;
    }
    tails.push_back(std::move(raw[i]));
    tail_ids.push_back(ids[i]);
    raw.erase(raw.begin() + static_cast<std::ptrdiff_t>(i));
    ids.erase(ids.begin() + static_cast<std::ptrdiff_t>(i));
  }
  ERD_CHECK(spec.holdout_subject == 0 || !tails.empty(), ErrorKind::kNotFound,
            "training set: subject ", spec.holdout_subject, " has no files of these actions in ",
            dataset.root().string(), ", nothing to hold out");
  ERD_CHECK(!raw.empty(), ErrorKind::kNotFound,
            "no training files left after excluding test duplicates",
            spec.holdout_subject > 0 ? " and the held-out subject" : "");
  // The cut lies on an even 50 fps frame, so the tails' "even" frames are the file's even
  // frames, and both phases hold out the same instants.
  if (spec.holdout_frames > 0) {
    tail_ids = ids;
    // The kept part must still hold training windows (the reference's windows are 150
    // frames after a skipped start); the tail needs no more than its own length.
    constexpr Index kKeptMin = 2 * 200;
    for (auto& m : raw) {
      const Index rows = m.frames.rows();
      const Index cut = (rows - 2 * spec.holdout_frames) / 2 * 2;
      ERD_CHECK(cut >= kKeptMin, ErrorKind::kInvalidArgument, m.name, ": ", rows,
                " frames at 50 fps cannot give ", spec.holdout_frames,
                " held-out frames at 25 fps and keep ", kKeptMin, " to train on");
      tails.push_back({m.frames.slice_rows(cut, rows - cut), m.fps, m.skeleton, m.name});
      m.frames = m.frames.slice_rows(0, cut);
    }
  }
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
  for (std::size_t i = 0; i < tails.size(); ++i) {
    for (Index phase = 0; phase < (spec.both_phases ? 2 : 1); ++phase) {
      Motion s = subsample(tails[i], 2, phase);
      const Index rows = spec.holdout_frames > 0 ? spec.holdout_frames : s.frames.rows();
      out.holdout.push_back({tail_ids[i].action, s.name, s.frames.slice_rows(0, rows)});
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
