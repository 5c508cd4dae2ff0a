// The held-out tails of a training set (TrainingSetSpec::holdout_frames): the last frames of
// every file, the same instants in both phases, left out of the training streams and of the
// normalisation statistics. Synthetic files, so no data set is needed.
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
  erd::testing::write_text(tmp.path() / "S1/walking_1.txt", erd::testing::synthetic_h36m_text(801, 1));
  erd::testing::write_text(tmp.path() / "S1/walking_2.txt", erd::testing::synthetic_h36m_text(900, 2));
  const H36mDataset dataset(tmp.path());
  TrainingSetSpec spec;
  spec.subjects = {1};
  spec.actions = {"walking"};
  spec.drop_test_duplicates = false;
  spec.holdout_frames = 150;
  NullProgress quiet;
  const TrainingSet set = build_training_set(dataset, spec, quiet);
  const Frames one = dataset.load({1, "walking", 1}).frames, two = dataset.load({1, "walking", 2}).frames;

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
    EXPECT_NE(std::string(e.what()).find("S1/walking_1: 801 frames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace erd::data
