#include "erd/io/motion_store.h"

#include <fstream>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace erd::io {
namespace {

using erd::testing::TempDir;
using erd::testing::throws_error;

Frames ramp(Index rows, Index cols, float base) {
  Frames f(rows, cols);
  for (Index t = 0; t < rows; ++t)
    for (Index d = 0; d < cols; ++d) f(t, d) = base + static_cast<float>(t) + 0.5f * d;
  return f;
}

void write_store(const std::filesystem::path& dir) {
  MotionStoreWriter w(dir, {25.0, 3, "skeleton text"});
  w.add({"a", "a.bvh", StoreSplit::kTrain, 0, 0}, ramp(5, 3, 0.0f));
  w.add({"b", "sub/b.bvh", StoreSplit::kTest, 0, 0}, ramp(2, 3, 100.0f));
  w.add({"c", "c.bvh", StoreSplit::kTrain, 0, 0}, ramp(4, 3, -7.0f));
  w.finish({1.0, 2.0, 3.0}, {0.5, 0.25, 1e-6});
}

TEST(MotionStore, ReadsBackWhatWasWritten) {
  TempDir tmp;
  const auto dir = tmp.path() / "s.store";
  write_store(dir);
  const MotionStore store(dir);
  EXPECT_EQ(store.info().fps, 25.0);
  EXPECT_EQ(store.info().dims, 3);
  EXPECT_EQ(store.info().skeleton_bvh, "skeleton text");
  ASSERT_EQ(store.streams().size(), 3u);
  EXPECT_EQ(store.streams()[1].source, "sub/b.bvh");
  EXPECT_EQ(store.streams()[2].first_row, 7);
  EXPECT_EQ(store.split(StoreSplit::kTrain), (std::vector<Index>{0, 2}));
  EXPECT_EQ(store.split(StoreSplit::kTest), (std::vector<Index>{1}));
  EXPECT_EQ(store.mean(), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(store.std()[2], 1e-6);
  EXPECT_EQ(store.load(0), ramp(5, 3, 0.0f));
  EXPECT_EQ(store.load(2), ramp(4, 3, -7.0f));
  std::vector<float> rows(2 * 3);
  store.read(2, 1, 2, rows.data());
  EXPECT_EQ(rows[0], -6.0f);
  EXPECT_EQ(rows[5], -7.0f + 2.0f + 1.0f);
  EXPECT_TRUE(throws_error([&] { store.read(2, 3, 2, rows.data()); }, ErrorKind::kInvalidArgument,
                           "outside stream \"c\" of 4 frames"));
}

TEST(MotionStore, NeverOverwritesADataSetAndCleansUpWhenNotFinished) {
  TempDir tmp;
  const auto dir = tmp.path() / "s.store";
  write_store(dir);
  EXPECT_TRUE(throws_error(
      [&] {
        MotionStoreWriter w(dir, {25.0, 3, ""});
      },
      ErrorKind::kInvalidArgument, "already holds a data set"));
  const auto other = tmp.path() / "t.store";
  {
    MotionStoreWriter w(other, {25.0, 3, ""});
    w.add({"a", "a.bvh", StoreSplit::kTrain, 0, 0}, ramp(5, 3, 0.0f));
  }  // destroyed without finish: no data set, no temporary file left
  EXPECT_TRUE(std::filesystem::is_empty(other));
  EXPECT_TRUE(throws_error([&] { MotionStore s(other); }, ErrorKind::kNotFound, "no index.json"));
}

TEST(MotionStore, RejectsBadStreams) {
  TempDir tmp;
  MotionStoreWriter w(tmp.path() / "s", {25.0, 3, ""});
  w.add({"a", "a.bvh", StoreSplit::kTrain, 0, 0}, ramp(5, 3, 0.0f));
  EXPECT_TRUE(throws_error(
      [&] {
        w.add({"a", "b.bvh", StoreSplit::kTrain, 0, 0}, ramp(2, 3, 0));
      },
      ErrorKind::kInvalidArgument, "two streams are named \"a\""));
  EXPECT_TRUE(throws_error(
      [&] {
        w.add({"b", "b.bvh", StoreSplit::kTrain, 0, 0}, ramp(2, 4, 0));
      },
      ErrorKind::kShape, "b.bvh: 4 dims, the data set has 3"));
  Frames nan = ramp(2, 3, 0.0f);
  nan(1, 1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(throws_error(
      [&] {
        w.add({"c", "c.bvh", StoreSplit::kTrain, 0, 0}, nan);
      },
      ErrorKind::kInvalidArgument, "c.bvh: a frame holds a value"));
}

TEST(MotionStore, DamagedFilesAreClearErrors) {
  TempDir tmp;
  const auto dir = tmp.path() / "s.store";
  write_store(dir);
  // frames.f32 cut short (a copy interrupted): the size no longer matches the index.
  std::filesystem::resize_file(dir / "frames.f32", 11 * 3 * 4 - 4);
  EXPECT_TRUE(throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse, "132 bytes"));
  std::filesystem::resize_file(dir / "frames.f32", 11 * 3 * 4);
  const std::string index = erd::testing::read_text(dir / "index.json");
  auto edit = [&](const std::string& from, const std::string& to) {
    std::string t = index;
    t.replace(t.find(from), from.size(), to);
    erd::testing::write_text(dir / "index.json", t);
  };
  edit("\"split\":\"test\"", "\"split\":\"held\"");
  EXPECT_TRUE(throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse,
                           "split must be \"train\" or \"test\", got \"held\""));
  edit("\"first_row\":7", "\"first_row\":8");
  EXPECT_TRUE(throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse,
                           "stream \"c\" starts at row 8, expected 7"));
  edit("\"version\":1", "\"version\":2");
  EXPECT_TRUE(throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse, "version 2"));
  edit("\"mean\":[1,2,3]", "\"mean\":[1,2]");
  EXPECT_TRUE(throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse,
                           "\"mean\" must be an array of 3 numbers"));
  edit("{\"format\"", "[{\"format\"");
  EXPECT_TRUE(
      throws_error([&] { MotionStore s(dir); }, ErrorKind::kParse, "index.json:2:1: expected"));
}

}  // namespace
}  // namespace erd::io
