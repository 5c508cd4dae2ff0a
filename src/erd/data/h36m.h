// File: data/h36m.h
//
// The Human3.6M exp-map data set on disk: `S{subject}/{action}_{subaction}.txt` (or
// `.txt.zst`, the project's compressed copy; `.txt` wins where both exist), 99 dims at
// 50 fps. Subjects, actions and the standard subject splits (docs/spec/protocol.md 1.4) live here.
//
//   H36mDataset data(resolve_data_dir(flag));
//   Motion walk = subsample(data.load({5, "walking", 1}));   // 1500 frames at 25 fps
//
// The data directory comes from a flag, else $ERD_DATA, else ../shared/data/h3.6m/dataset.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "erd/core/progress.h"
#include "erd/data/motion.h"

namespace erd::data {

// The reference's "all" order (Martinez, define_actions).
inline constexpr std::array<std::string_view, 15> kH36mActions = {
    "walking",     "eating",      "smoking", "discussion", "directions",
    "greeting",    "phoning",     "posing",  "purchases",  "sitting",
    "sittingdown", "takingphoto", "waiting", "walkingdog", "walkingtogether"};
inline constexpr std::array<int, 7> kH36mSubjects = {1, 5, 6, 7, 8, 9, 11};
inline constexpr double kH36mFps = 50.0;
inline constexpr int kTestSubject = 5;

// The ERD paper's training activities for ERD, LSTM-3LR, CRBM and the 6-gram (ERD section 4).
inline constexpr std::array<std::string_view, 3> kErdPaperActions = {"walking", "eating",
                                                                     "smoking"};

struct SequenceId {
  int subject = 0;
  std::string action;
  int subaction = 0;
  bool operator==(const SequenceId&) const = default;
};
std::string sequence_name(const SequenceId& id);  // "S5/walking_1"

struct SubjectSplit {
  std::string name;
  std::vector<int> train;
  std::vector<int> validation;
  std::vector<int> test;
};
// Train 1, 6, 7, 8, 9, 11 / test 5 (Martinez; SRNN 'final').
SubjectSplit standard_split();
// Train 1, 6, 7, 8, 9 / validation 11 / test 5 (SRNN 'validate', LTD, HisRepItself).
SubjectSplit validation_split();

// "all" -> the 15 actions; otherwise a comma-separated list, each checked against the
// action names (kInvalidArgument naming the unknown one).
std::vector<std::string> parse_actions(std::string_view list);

// flag, else $ERD_DATA, else ../shared/data/h3.6m/dataset (relative to the working
// directory). Returns the first candidate that is a directory, or nullopt.
std::optional<std::filesystem::path> find_data_dir(const std::optional<std::string>& flag);
// As find_data_dir, but throws kNotFound naming every place it looked.
std::filesystem::path resolve_data_dir(const std::optional<std::string>& flag);

class H36mDataset {
 public:
  explicit H36mDataset(std::filesystem::path root);  // throws kNotFound if not a directory

  const std::filesystem::path& root() const { return root_; }
  // The file of a sequence, `.txt` preferred over `.txt.zst`; nullopt when neither exists.
  std::optional<std::filesystem::path> file(const SequenceId& id) const;
  bool has(const SequenceId& id) const { return file(id).has_value(); }

  // All (subject, action, subaction) of the given subjects and actions, in that order.
  static std::vector<SequenceId> sequences(const std::vector<int>& subjects,
                                           const std::vector<std::string>& actions);
  std::vector<SequenceId> missing(const std::vector<SequenceId>& ids) const;

  // Raw 50 fps frames; a missing file is kNotFound naming it.
  Motion load(const SequenceId& id) const;
  // Loads in parallel (core::threads()), in the order given.
  std::vector<Motion> load_all(const std::vector<SequenceId>& ids, ProgressSink& progress) const;

 private:
  std::filesystem::path root_;
};

// Indices of the training motions whose frames equal, value for value, those of some test
// motion. The project's copy of the release has such pairs: S8/smoking_1,2 = S5/smoking_1,2,
// S6/posing_1,2 = S5/posing_1,2 and S11/sittingdown_2 = S5/sittingdown_2, so a model
// trained on "subjects 1, 6, 7, 8, 9, 11" would have seen those test sequences.
std::vector<std::size_t> find_duplicates(const std::vector<Motion>& train,
                                         const std::vector<Motion>& test);

// Those training files of the release, by name, as find_duplicates finds them over every
// subject and action (tests/data/h36m_test.cpp checks the list against the data). A training
// set drops them by this list, so that building it reads no subject-5 file: a trainer that
// validates on held-out training data then touches the test subject nowhere
// (docs/spec/validation.md).
const std::vector<SequenceId>& known_test_duplicates();

}  // namespace erd::data
