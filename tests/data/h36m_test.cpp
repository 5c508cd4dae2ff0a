#include "erd/data/h36m.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "erd/core/parallel.h"

#include "tests/test_util.h"

namespace erd::data {
namespace {

TEST(H36mDataset, PrefersPlainTextOverZstdAndReportsMissingFilesByName) {
  erd::testing::TempDir tmp;
  erd::testing::write_text(tmp.path() / "S5/walking_1.txt",
                           erd::testing::synthetic_h36m_text(10, 0.0));
  erd::testing::write_text(tmp.path() / "S5/walking_1.txt.zst", "not read: .txt wins");
  const H36mDataset d(tmp.path());
  EXPECT_EQ(d.file({5, "walking", 1})->filename(), "walking_1.txt");
  EXPECT_EQ(d.load({5, "walking", 1}).frames.rows(), 10);
  EXPECT_FALSE(d.has({5, "walking", 2}));
  try {
    d.load({5, "walking", 2});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("S5/walking_2"), std::string::npos) << e.what();
  }
  const auto missing = d.missing(H36mDataset::sequences({5}, {"walking"}));
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(sequence_name(missing[0]), "S5/walking_2");
}

TEST(H36mDataset, LoadsInParallelExactlyAsSerially) {
  // Run under ThreadSanitizer by scripts/sanitize.sh: the parallel loader's workers write
  // disjoint slots of one vector and report progress through one sink.
  erd::testing::TempDir tmp;
  for (int s : {1, 6, 7, 8})
    for (int a = 1; a <= 2; ++a)
      erd::testing::write_text(
          tmp.path() / ("S" + std::to_string(s)) / ("walking_" + std::to_string(a) + ".txt"),
          erd::testing::synthetic_h36m_text(40 + s + a, 0.1 * s + a));
  const H36mDataset d(tmp.path());
  const auto ids = H36mDataset::sequences({1, 6, 7, 8}, {"walking"});
  NullProgress quiet;
  core::set_threads(1);
  const auto serial = d.load_all(ids, quiet);
  core::set_threads(2);
  const auto parallel = d.load_all(ids, quiet);
  core::set_threads(1);
  ASSERT_EQ(serial.size(), parallel.size());
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(serial[k].name, parallel[k].name);
    EXPECT_EQ(serial[k].frames, parallel[k].frames);
  }
}

TEST(H36mDataset, NotADirectoryIsNotFound) {
  EXPECT_THROW(H36mDataset("/nonexistent/h36m"), Error);
  EXPECT_FALSE(find_data_dir(std::string("/nonexistent/h36m")).has_value());
  EXPECT_THROW(resolve_data_dir(std::string("/nonexistent/h36m")), Error);
}

TEST(Subsample, KeepsEvenOrOddRawFrames) {
  Frames raw(5, 1);
  for (Index t = 0; t < 5; ++t) raw(t, 0) = static_cast<float>(t);
  const Motion m{raw, 50.0, nullptr, "x"};
  const Motion even = subsample(m);
  ASSERT_EQ(even.frames.rows(), 3);
  EXPECT_EQ(even.frames(2, 0), 4.0f);
  EXPECT_EQ(even.fps, 25.0);
  const Motion odd = subsample(m, 2, 1);
  ASSERT_EQ(odd.frames.rows(), 2);
  EXPECT_EQ(odd.frames(0, 0), 1.0f);
  EXPECT_THROW(subsample(m, 2, 2), Error);
}

TEST(ParseActions, AcceptsAllAndListsAndRejectsUnknownNames) {
  EXPECT_EQ(parse_actions("all").size(), 15u);
  EXPECT_EQ(parse_actions("walking,eating,walking"),
            (std::vector<std::string>{"walking", "eating"}));
  try {
    parse_actions("walking,jumping");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("\"jumping\""), std::string::npos);
  }
}

TEST(SubjectSplits, AreTheLiteraturesSplits) {
  EXPECT_EQ(standard_split().train, (std::vector<int>{1, 6, 7, 8, 9, 11}));
  EXPECT_EQ(standard_split().test, (std::vector<int>{5}));
  EXPECT_EQ(validation_split().train, (std::vector<int>{1, 6, 7, 8, 9}));
  EXPECT_EQ(validation_split().validation, (std::vector<int>{11}));
}

TEST(H36mRealData, Has189FilesAndExactlyTheDocumentedMissingOnes) {
  ERD_REQUIRE_DATA(dir);
  const H36mDataset d(dir);
  const std::vector<int> subjects(kH36mSubjects.begin(), kH36mSubjects.end());
  const auto missing = d.missing(H36mDataset::sequences(subjects, parse_actions("all")));
  std::vector<std::string> names;
  for (const auto& id : missing) names.push_back(sequence_name(id));
  std::sort(names.begin(), names.end());
  std::vector<std::string> expected = {
      "S5/directions_1",  "S5/discussion_1",  "S5/discussion_2", "S5/sittingdown_1", "S5/waiting_1",
      "S5/waiting_2",     "S7/discussion_1",  "S7/discussion_2", "S7/phoning_1",     "S7/sitting_1",
      "S7/sittingdown_1", "S7/sittingdown_2", "S7/smoking_1",    "S7/smoking_2",     "S7/waiting_1",
      "S7/waiting_2",     "S9/discussion_1",  "S9/discussion_2", "S9/smoking_1",     "S9/smoking_2",
      "S11/sittingdown_1"};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
}

TEST(H36mRealData, SubjectFiveWalkingHasTheDocumentedLengths) {
  ERD_REQUIRE_DATA(dir);
  const H36mDataset d(dir);
  EXPECT_EQ(d.load({5, "walking", 1}).frames.rows(), 3000);
  EXPECT_EQ(subsample(d.load({5, "walking", 1})).frames.rows(), 1500);
  EXPECT_EQ(subsample(d.load({5, "walking", 2})).frames.rows(), 1261);
}

// Over every training subject and action: the duplicates found by content are the list a
// training set drops by name (known_test_duplicates), so that list may stand in for the search.
TEST(H36mRealData, TheKnownTestDuplicatesAreTheOnesFoundByContent) {
  ERD_REQUIRE_DATA(dir);
  const H36mDataset d(dir);
  NullProgress quiet;
  const std::vector<std::string> all(kH36mActions.begin(), kH36mActions.end());
  auto present = [&](std::vector<SequenceId> ids) {
    std::erase_if(ids, [&](const SequenceId& id) { return !d.has(id); });
    return ids;
  };
  const std::vector<SequenceId> test_ids = present(H36mDataset::sequences({5}, all));
  const std::vector<SequenceId> train_ids =
      present(H36mDataset::sequences(standard_split().train, all));
  const auto train = d.load_all(train_ids, quiet);
  std::vector<std::string> found;
  for (std::size_t i : find_duplicates(train, d.load_all(test_ids, quiet)))
    found.push_back(train[i].name);
  std::vector<std::string> listed;
  for (const SequenceId& id : known_test_duplicates()) listed.push_back(sequence_name(id));
  std::sort(found.begin(), found.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(found, listed);
  EXPECT_EQ(listed.size(), 5u);
}

}  // namespace
}  // namespace erd::data
