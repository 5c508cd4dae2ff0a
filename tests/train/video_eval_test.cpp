// The methods of erd video-eval run over rendered clips (train/video_eval.h), on the real mocap
// with a tiny untrained detector: which methods run in which order, what each frame carries,
// and the checks of the files against the task.
#include "erd/train/video_eval.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/core/rng.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

// Keeps what the sink is given: the clips, and the frames with their methods' joints.
struct Frames final : VideoFrameSink {
  void next_clip() override { ++clips; }
  void add(const VideoScoredFrame& f) override {
    EXPECT_EQ(f.clip, clips - 1);
    frames.push_back(f);
  }
  Index clips = 0;
  std::vector<VideoScoredFrame> frames;
};

std::string tiny_pf(const std::filesystem::path& dir) {
  models::TwoScalePoseCnn model(14, 64);
  Rng rng(1);
  model.init(rng);
  const auto path = dir / "pf.safetensors";
  save_pose_model(path, model, {});
  return path.string();
}

VideoEvalOptions options() {
  VideoEvalOptions o;
  o.actions = {"walking"};
  o.clip = 3;
  o.clip_every = 2000;
  return o;
}

TEST(VideoEvaluation, LabelsWithThePfViterbiAndTheOracleOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  NullProgress quiet;
  const data::H36mDataset dataset(dir);
  VideoEvalOptions o = options();
  o.pf = tiny_pf(tmp.path());
  VideoEvaluation run(dataset, o, quiet);
  EXPECT_EQ(run.methods(), (std::vector<std::string>{"PF", "VITERBI", "Oracle"}));
  EXPECT_EQ(run.pf_method(), 0);
  EXPECT_EQ(run.viterbi_method(), 1);
  EXPECT_EQ(run.baseline_methods(), (std::vector<Index>{0, 1}));
  ASSERT_EQ(run.sequences(), 2);
  EXPECT_EQ(run.clips() % 4, 0);  // every clip seen by the four cameras
  Frames sink;
  run.run(sink, quiet);
  const Index grid = models::TwoScalePoseCnn(14, 64).grid();
  EXPECT_EQ(sink.clips, run.clips());
  ASSERT_EQ(static_cast<Index>(sink.frames.size()), run.clips() * o.clip);
  for (const VideoScoredFrame& f : sink.frames) {
    ASSERT_EQ(f.predicted.size(), 3u);
    ASSERT_NE(f.crop, nullptr);
    EXPECT_EQ(f.crop_side, 64);
    EXPECT_GT(f.normaliser, 10.0);
    // The Oracle is the true cell's centre on the detector's grid over the frame's box.
    for (std::size_t k = 0; k < 14; ++k)
      EXPECT_EQ(f.predicted[2][k], video::cell_centre(f.truth[k], f.box, grid));
  }
  EXPECT_EQ(sink.frames[1].frame, 1);
}

TEST(VideoEvaluation, ForecastsScoreTheFrame400MsLaterOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const data::H36mDataset dataset(dir);
  VideoEvalOptions o = options();
  o.clip_every = 200;  // beyond the first frames, where the subject may stand
  o.forecast = true;
  VideoEvaluation run(dataset, o, quiet);  // no network: the exact bounds and the Oracle
  EXPECT_EQ(run.methods(), (std::vector<std::string>{"NM-exact", "CV-exact", "Oracle"}));
  EXPECT_EQ(run.pf_method(), -1);
  Frames sink;
  run.run(sink, quiet);
  ASSERT_FALSE(sink.frames.empty());
  // NM-exact is the true joints of the frame seen: walking moves them in 400 ms.
  double moved = 0.0;
  for (const VideoScoredFrame& f : sink.frames) {
    EXPECT_EQ(f.crop, nullptr);
    moved = std::max(moved, (f.predicted[0][12] - f.truth[12]).norm() / f.normaliser);
  }
  EXPECT_GT(moved, 0.2);
}

TEST(VideoEvaluation, RejectsFilesThatDoNotFitTheTaskOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  NullProgress quiet;
  const data::H36mDataset dataset(dir);
  models::VideoErdConfig mc;
  mc.input = 64;
  mc.hidden = 4;
  mc.decoder = 4;
  models::VideoErd labeller(mc);
  Rng rng(2);
  labeller.init(rng);
  const auto path = tmp.path() / "label.safetensors";
  save_video_erd(path, labeller, {});
  VideoEvalOptions o = options();
  o.erds = {path.string()};
  o.erd_names = {"A", "B"};
  EXPECT_TRUE(erd::testing::throws_error([&] { VideoEvaluation(dataset, o, quiet); },
                                         ErrorKind::kInvalidArgument,
                                         "--erd-names: 2 names for 1"));
  o.erd_names = {"A"};
  o.forecast = true;  // a labeller where forecasters are scored
  EXPECT_TRUE(erd::testing::throws_error([&] { VideoEvaluation(dataset, o, quiet); },
                                         ErrorKind::kInvalidArgument,
                                         "frames ahead; --task forecast"));
  o.forecast = false;
  o.pf = tiny_pf(tmp.path());
  o.erds = {path.string(), path.string()};
  o.erd_names = {};
  const VideoEvaluation run(dataset, o, quiet);
  EXPECT_EQ(run.methods(), (std::vector<std::string>{"PF", "VITERBI", "ERD", "ERD-2", "Oracle"}));
  EXPECT_EQ(run.erd_methods(), (std::vector<Index>{2, 3}));
  o.clip = 100000;
  EXPECT_TRUE(erd::testing::throws_error([&] { VideoEvaluation(dataset, o, quiet); },
                                         ErrorKind::kInvalidArgument, "no sequence holds a clip"));
}

}  // namespace
}  // namespace erd::train
