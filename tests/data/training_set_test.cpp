// The held-out tails of a training set (TrainingSetSpec::holdout_frames): the last frames of
// every file, the same instants in both phases, left out of the training streams and of the
// normalisation statistics; and a held-out subject (holdout_subject): all its files, nothing of
// them trained on or in the statistics. Synthetic files, so no data set is needed.
#include "erd/data/training_set.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace erd::data {
namespace {

// Row r of `f` equals raw frame `raw` of `m`.
void expect_row(const Frames& f, Index r, const Frames& m, Index raw) {
  ASSERT_LT(r, f.rows());
  ASSERT_LT(raw, m.rows());
  const auto a = f.row(r), b = m.row(raw);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << "row " << r << ", raw " << raw;
}

TEST(TrainingSet, HeldOutTailsAreTheLastFramesOfEveryFileInBothPhases) {
  erd::testing::TempDir tmp;
  // An odd length: the cut lies on an even frame, so "even" stays the file's even frames.
  erd::testing::write_text(tmp.path() / "S1/walking_1.txt",
                           erd::testing::synthetic_h36m_text(801, 1));
  erd::testing::write_text(tmp.path() / "S1/walking_2.txt",
                           erd::testing::synthetic_h36m_text(900, 2));
  const H36mDataset dataset(tmp.path());
  TrainingSetSpec spec;
  spec.subjects = {1};
  spec.actions = {"walking"};
  spec.drop_test_duplicates = false;
  spec.holdout_frames = 150;
  NullProgress quiet;
  const TrainingSet set = build_training_set(dataset, spec, quiet);
  const Frames one = dataset.load({1, "walking", 1}).frames,
               two = dataset.load({1, "walking", 2}).frames;

  // File 1: 801 frames, cut at (801 - 300) / 2 * 2 = 500; file 2: at 600.
  ASSERT_EQ(set.streams.size(), 4u);
  ASSERT_EQ(set.holdout.size(), 4u);
  EXPECT_EQ(set.raw_frames, 500 + 600);
  const Index kept[] = {250, 250, 300, 300};
  for (int s = 0; s < 4; ++s) {
    EXPECT_EQ(set.streams[s].rows(), kept[s]) << s;
    EXPECT_EQ(set.holdout[s].frames.rows(), 150) << s;
    EXPECT_EQ(set.holdout[s].action, "walking");
  }
  EXPECT_EQ(set.holdout[0].name, "S1/walking_1 (even)");
  EXPECT_EQ(set.holdout[1].name, "S1/walking_1 (phase 1)");
  expect_row(set.streams[0], 249, one, 498);  // the last even frame trained on
  expect_row(set.holdout[0].frames, 0, one, 500);
  expect_row(set.holdout[0].frames, 149, one, 798);
  expect_row(set.streams[1], 249, one, 499);
  expect_row(set.holdout[1].frames, 0, one, 501);
  expect_row(set.holdout[1].frames, 149, one, 799);
  expect_row(set.holdout[2].frames, 0, two, 600);
  expect_row(set.holdout[3].frames, 149, two, 899);

  // The statistics are those of the kept frames alone.
  const Frames a = one.slice_rows(0, 500), b = two.slice_rows(0, 600);
  const std::vector<const Frames*> kept_frames = {&a, &b};
  const NormStats kept_stats = compute_norm_stats(kept_frames);
  EXPECT_EQ(set.norm.mean, kept_stats.mean);
  EXPECT_EQ(set.norm.std, kept_stats.std);

  // Without a holdout the same files are all trained on.
  spec.holdout_frames = 0;
  const TrainingSet all = build_training_set(dataset, spec, quiet);
  EXPECT_TRUE(all.holdout.empty());
  EXPECT_EQ(all.raw_frames, 801 + 900);
  EXPECT_EQ(all.streams[0].rows(), 401);

  // A file too short to give its tail and keep 400 frames to train on is named.
  spec.holdout_frames = 250;
  try {
    build_training_set(dataset, spec, quiet);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("S1/walking_1: 801 frames"), std::string::npos)
        << e.what();
  }
}

TEST(TrainingSet, AHeldOutSubjectIsLeftOutWholeAndIsTheHeldOutData) {
  erd::testing::TempDir tmp;
  erd::testing::write_text(tmp.path() / "S1/walking_1.txt",
                           erd::testing::synthetic_h36m_text(801, 1));
  erd::testing::write_text(tmp.path() / "S9/walking_1.txt",
                           erd::testing::synthetic_h36m_text(700, 2));
  erd::testing::write_text(tmp.path() / "S9/eating_2.txt",
                           erd::testing::synthetic_h36m_text(600, 3));
  erd::testing::write_text(tmp.path() / "S1/eating_1.txt",
                           erd::testing::synthetic_h36m_text(500, 4));
  const H36mDataset dataset(tmp.path());
  TrainingSetSpec spec;
  spec.subjects = {1, 9};
  spec.actions = {"walking", "eating"};
  spec.drop_test_duplicates = false;
  spec.holdout_subject = 9;
  NullProgress quiet;
  const TrainingSet set = build_training_set(dataset, spec, quiet);
  const Frames s1w = dataset.load({1, "walking", 1}).frames,
               s1e = dataset.load({1, "eating", 1}).frames;
  const Frames s9w = dataset.load({9, "walking", 1}).frames,
               s9e = dataset.load({9, "eating", 2}).frames;

  ASSERT_EQ(set.stream_names.size(), 4u);
  for (const auto& n : set.stream_names) EXPECT_EQ(n.rfind("S1/", 0), 0u) << n;
  EXPECT_EQ(set.raw_frames, 801 + 500);
  ASSERT_EQ(set.holdout.size(), 4u);
  EXPECT_EQ(set.holdout[0].name, "S9/walking_1 (even)");
  EXPECT_EQ(set.holdout[0].action, "walking");
  EXPECT_EQ(set.holdout[1].name, "S9/walking_1 (phase 1)");
  EXPECT_EQ(set.holdout[2].action, "eating");
  EXPECT_EQ(set.holdout[0].frames.rows(), 350);  // the whole file at 25 fps
  EXPECT_EQ(set.holdout[3].frames.rows(), 300);
  expect_row(set.holdout[0].frames, 349, s9w, 698);
  expect_row(set.holdout[3].frames, 0, s9e, 1);
  // The statistics are subject 1's alone.
  const std::vector<const Frames*> kept = {&s1w, &s1e};
  EXPECT_EQ(set.norm.mean, compute_norm_stats(kept).mean);
  EXPECT_EQ(set.norm.std, compute_norm_stats(kept).std);

  // Misuse is named: a subject that is not trained on, or one without files of the actions.
  spec.holdout_subject = 7;
  try {
    build_training_set(dataset, spec, quiet);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("subject 7 is not a training subject"), std::string::npos)
        << e.what();
  }
  spec.subjects = {1, 7, 9};
  try {
    build_training_set(dataset, spec, quiet);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("subject 7 has no files of these actions"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace erd::data
