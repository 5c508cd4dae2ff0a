#include "erd/train/corpus.h"

#include <gtest/gtest.h>

#include "erd/data/normalization.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_motion.h"
#include "erd/io/motion_store.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

using erd::testing::synthetic_bvh_text;
using erd::testing::TempDir;
using erd::testing::throws_error;
using erd::testing::write_text;

TEST(Corpus, ABvhFolderBecomesAStoreWithTheHeldOutFilesApart) {
  TempDir tmp;
  const auto in = tmp.path() / "mocap";
  write_text(in / "s1/walk_01.bvh", synthetic_bvh_text(90, 0.0));
  write_text(in / "s1/walk_02.bvh", synthetic_bvh_text(60, 1.0));
  write_text(in / "s2/walk_01.bvh", synthetic_bvh_text(75, 2.0));
  write_text(in / "notes.md", "not motion");
  NullProgress quiet;
  CorpusOptions o;
  o.inputs = {in};
  o.out = tmp.path() / "s.store";
  o.fps = 15;  // half the files' 30 fps
  o.test = {"s2/*"};
  const CorpusSummary s = build_corpus(o, quiet);
  EXPECT_EQ(s.train_files, 2);
  EXPECT_EQ(s.test_files, 1);
  EXPECT_EQ(s.dims, 24);
  EXPECT_EQ(s.fps, 15.0);
  const io::MotionStore store(o.out);
  ASSERT_EQ(store.streams().size(), 3u);
  EXPECT_EQ(store.streams()[0].name, "s1/walk_01");
  EXPECT_EQ(store.streams()[2].split, io::StoreSplit::kTest);
  // Each stream is exactly what bvh_to_motion gives for its file at the store's rate.
  const io::BvhMotion m = io::bvh_to_motion(io::read_bvh(in / "s1/walk_02.bvh"), {15.0, 1.0});
  EXPECT_EQ(store.load(1), m.frames);
  EXPECT_EQ(store.streams()[0].frames, 45);
  // The statistics are those of the two training files; the root's constant z is ignored.
  data::RunningMoments moments;
  moments.add(store.load(0));
  moments.add(store.load(1));
  for (std::size_t d = 0; d < 24; ++d) EXPECT_NEAR(store.mean()[d], moments.mean()[d], 1e-12);
  // The skeleton is kept as BVH text that parses to the files' hierarchy.
  const io::Bvh skeleton = io::parse_bvh(store.info().skeleton_bvh, "skeleton");
  EXPECT_EQ(skeleton.nodes.size(), 7u);
  EXPECT_EQ(skeleton.nodes[1].name, "Spine");
}

TEST(Corpus, OneSkeletonAndOneKindOfFilePerDataSet) {
  TempDir tmp;
  NullProgress quiet;
  CorpusOptions o;
  o.inputs = {tmp.path() / "in"};
  o.out = tmp.path() / "s.store";
  write_text(tmp.path() / "in/a.bvh", synthetic_bvh_text(20, 0.0));
  write_text(tmp.path() / "in/b.bvh", synthetic_bvh_text(20, 0.0, 1.0 / 30, "Chest"));
  EXPECT_TRUE(throws_error([&] { build_corpus(o, quiet); }, ErrorKind::kInvalidArgument,
                           "b.bvh: its joints differ from those of"));
  std::filesystem::remove_all(o.out);
  std::filesystem::remove(tmp.path() / "in/b.bvh");
  write_text(tmp.path() / "in/c.txt", erd::testing::synthetic_h36m_text(10, 0.0));
  EXPECT_TRUE(throws_error([&] { build_corpus(o, quiet); }, ErrorKind::kInvalidArgument,
                           "one data set holds one kind of file"));
  std::filesystem::remove(tmp.path() / "in/c.txt");
  o.test = {"*.bvh"};
  EXPECT_TRUE(throws_error([&] { build_corpus(o, quiet); }, ErrorKind::kInvalidArgument,
                           "every file matches --test"));
}

TEST(Corpus, ExpmapFilesAreThinnedByAnIntegerStep) {
  TempDir tmp;
  write_text(tmp.path() / "in/S1/walking_1.txt", erd::testing::synthetic_h36m_text(41, 0.0));
  NullProgress quiet;
  CorpusOptions o;
  o.inputs = {tmp.path() / "in"};
  o.out = tmp.path() / "s.store";
  o.fps = 25;
  const CorpusSummary s = build_corpus(o, quiet);
  EXPECT_EQ(s.dims, 99);
  EXPECT_EQ(s.train_frames, 21);  // frames 0, 2, ..., 40
  o.fps = 20;
  o.out = tmp.path() / "t.store";
  EXPECT_TRUE(throws_error([&] { build_corpus(o, quiet); }, ErrorKind::kInvalidArgument,
                           "can be thinned to 50/N fps only"));
}

}  // namespace
}  // namespace erd::train
