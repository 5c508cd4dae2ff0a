// The video ERD's training recipe on synthetic mocap (tests/test_util.h's smooth motion in the
// H3.6M text format, rendered by the real renderer at 64 px): the frozen and slower encoder,
// held-out subjects kept out of the training samples, the held-out score and model
// selection, and a forecaster started from a labeller file.
#include "erd/train/video_erd_training.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/train/pose_training.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

// Walking of subjects 1, 6 and 9 (two each) and 5, 400 frames at 50 fps (200 at 25 fps).
class SyntheticVideo : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int s : {1, 6, 9, 5})
      for (int a : {1, 2})
        erd::testing::write_text(
            tmp_.path() / ("S" + std::to_string(s)) / ("walking_" + std::to_string(a) + ".txt"),
            erd::testing::synthetic_h36m_text(400, 0.3 * s + a));
    dataset_ = std::make_unique<data::H36mDataset>(tmp_.path());
  }
  VideoData data(const std::vector<int>& subjects) const {
    NullProgress quiet;
    return VideoData(*dataset_, subjects, {"walking"}, 1, quiet);
  }
  // A tiny ERD on 64 px crops (4 x 4 maps), its encoder as if copied from a PF.
  static models::VideoErdConfig tiny(Index reduce = 0) {
    return {14, 64, {4, 6, 6, 6, 6}, 5, 6, false, reduce};
  }
  static std::unique_ptr<models::VideoErd> model(const models::VideoErdConfig& c) {
    auto m = std::make_unique<models::VideoErd>(c);
    Rng rng(4);
    m->init(rng);
    return m;
  }
  static VideoErdTrainConfig recipe() {
    VideoErdTrainConfig t;
    t.batch = 2;
    t.steps = 3;
    t.iterations = 100;
    t.lr = {1e-3, {}};
    return t;
  }
  static std::vector<float> values(const models::VideoErd& m) {
    return {m.params().params().begin(), m.params().params().end()};
  }

  erd::testing::TempDir tmp_;
  std::unique_ptr<data::H36mDataset> dataset_;
};

// The first freeze_encoder steps change every new tensor and no encoder value; then the
// encoder trains too.
TEST_F(SyntheticVideo, AFrozenEncoderKeepsItsWeightsWhileTheNewLayersTrain) {
  const VideoData d = data({1, 6});
  auto m = model(tiny(3));
  VideoErdTrainConfig t = recipe();
  t.freeze_encoder = 1;
  VideoErdTrainer trainer(*m, d, t);
  const std::vector<float> start = values(*m);
  trainer.step();
  const std::vector<float> frozen = values(*m);
  for (const auto& e : m->params().entries()) {
    Index changed = 0;
    for (Index i = e.offset; i < e.offset + e.size; ++i)
      changed += frozen[static_cast<std::size_t>(i)] != start[static_cast<std::size_t>(i)] ? 1 : 0;
    if (models::VideoErd::in_encoder(e.name)) {
      EXPECT_EQ(changed, 0) << e.name;
    } else {
      EXPECT_GT(changed, 0) << e.name;
    }
  }
  trainer.step();
  const auto& conv1 = m->params().entry(*m->params().find("fine.conv1.weight"));
  Index thawed = 0;
  for (Index i = conv1.offset; i < conv1.offset + conv1.size; ++i)
    thawed +=
        values(*m)[static_cast<std::size_t>(i)] != frozen[static_cast<std::size_t>(i)] ? 1 : 0;
  EXPECT_GT(thawed, 0);
}

// An encoder rate of 0 is freezing, to the bit, moments included; a rate of 0.5 halves the
// encoder's first step and leaves the new layers' step as it was.
TEST_F(SyntheticVideo, TheEncoderLearningRateScalesItsStepAndZeroIsFreezing) {
  const VideoData d = data({1, 6});
  auto frozen = model(tiny()), zero = model(tiny());
  VideoErdTrainConfig a = recipe(), b = recipe();
  a.freeze_encoder = 3;
  b.encoder_lr_scale = 0.0;
  VideoErdTrainer ta(*frozen, d, a), tb(*zero, d, b);
  for (int k = 0; k < 3; ++k) {
    ta.step();
    tb.step();
  }
  EXPECT_EQ(values(*frozen), values(*zero));
  EXPECT_EQ(ta.adam().m, tb.adam().m);
  EXPECT_EQ(ta.adam().v, tb.adam().v);

  auto full = model(tiny()), half = model(tiny());
  const std::vector<float> start = values(*full);
  VideoErdTrainConfig h = recipe();
  h.encoder_lr_scale = 0.5;
  VideoErdTrainer tf(*full, d, recipe()), th(*half, d, h);
  tf.step();
  th.step();
  const std::vector<float> f = values(*full), g = values(*half);
  for (const auto& e : full->params().entries()) {
    for (Index i = e.offset; i < e.offset + e.size; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (models::VideoErd::in_encoder(e.name)) {
        // The step is scaled after it is taken: each weight is rounded twice, two float ulps.
        ASSERT_NEAR(g[k] - start[k], 0.5 * (f[k] - start[k]),
                    2.5e-7 * (std::abs(start[k]) + std::abs(f[k] - start[k])))
            << e.name;
      } else {
        ASSERT_EQ(g[k], f[k]) << e.name;
      }
    }
  }
}

// The held-out subject is left out of the training subjects, so no training step of any task
// ever draws one of its sequences; its clips come from its own data, drawn from the seed.
TEST_F(SyntheticVideo, TheHeldOutSubjectIsNeverSampledForTraining) {
  EXPECT_EQ(training_subjects(0), (std::vector<int>{1, 6, 7, 8, 9, 11}));
  EXPECT_EQ(training_subjects(9), (std::vector<int>{1, 6, 7, 8, 11}));
  EXPECT_TRUE(erd::testing::throws_error([] { training_subjects(5); }, ErrorKind::kInvalidArgument,
                                         "expected one of the training subjects"));
  const VideoData d = data(training_subjects(9));
  ASSERT_EQ(d.sequences(), 4);  // S1 and S6, two each
  auto m = model(tiny());
  VideoErdTrainer erd(*m, d, recipe());
  models::TwoScalePoseCnn pf(14, 64, {4, 6, 6, 6, 6});
  PoseTrainConfig pc;
  pc.batch = 4;
  PoseTrainer pose(pf, d, pc);
  std::set<int> seen;
  for (long long it = 0; it < 200; ++it) {
    for (const ClipPick& p : erd.picks(it)) seen.insert(d.subject(p.sequence));
    for (const CropPick& p : pose.picks(it)) seen.insert(d.subject(p.sequence));
  }
  EXPECT_EQ(seen, (std::set<int>{1, 6}));
  // The held-out clips: a function of the seed, the same for the PF and the ERD.
  const VideoData held = data({9});
  const VideoClipSet a = seeded_clips(held, 3, 3, 0, 64, 4, 1),
                     b = seeded_clips(held, 3, 3, 0, 64, 4, 1);
  const VideoClipSet c = seeded_clips(held, 3, 3, 0, 64, 4, 2);
  EXPECT_EQ(a.fine, b.fine);
  EXPECT_NE(a.fine, c.fine);
  ASSERT_EQ(a.truth.size(), 9u);
}

// PCK@0.2 of a clip set: a joint counts when its highest cell's centre is within 0.2
// normalisers of the truth. One frame, a 120 px box on a 12 x 12 grid (10 px cells), a
// normaliser of 50 px (radius 10 px): joints 5 px from their cell's centre count, 15 px not.
TEST(ClipScore, CountsTheJointsWhoseHighestCellIsWithinTheRadius) {
  VideoClipSet set;
  set.clips = set.steps = 1;
  VideoSample truth;
  truth.box = {0.0, 0.0, 120.0};
  truth.normaliser = 50.0;
  std::vector<float> maps(14 * 144, 0.0f);
  for (Index k = 0; k < 14; ++k) {
    const Index cell = k * 10 % 144;  // row k * 10 / 12, column k * 10 % 12
    maps[static_cast<std::size_t>(k * 144 + cell)] = 1.0f;
    const Eigen::Vector2d centre(10.0 * static_cast<double>(cell % 12) + 5.0,
                                 10.0 * static_cast<double>(cell / 12) + 5.0);
    truth.joints.push_back(centre + Eigen::Vector2d(k < 6 ? 5.0 : 15.0, 0.0));
  }
  set.truth = {truth};
  EXPECT_EQ(pck_hits(maps.data(), set, 0, 1, 12, kSelectionRadius), 6);
  EXPECT_THROW(pck_hits(maps.data(), set, 0, 2, 12, kSelectionRadius), Error);
  // Selection: the higher PCK wins, then the lower loss; an equal score is not better.
  EXPECT_TRUE(better_score({9.0, 0.5}, {1.0, 0.4}));
  EXPECT_TRUE(better_score({1.0, 0.5}, {2.0, 0.5}));
  EXPECT_FALSE(better_score({1.0, 0.5}, {1.0, 0.5}));
  EXPECT_FALSE(better_score({1.0, 0.4}, {0.5, 0.5}));
}

// The trainers score a clip set without changing a parameter: the PF frame by frame in
// batches, the ERD clip by clip; scoring the targets' own maps would be the Oracle.
TEST_F(SyntheticVideo, BothTrainersScoreAClipSetWithoutChangingAParameter) {
  const VideoData d = data({1});
  const VideoClipSet set = seeded_clips(data({9}), 2, 3, 0, 64, 4, 1);
  auto m = model(tiny());
  VideoErdTrainer erd(*m, d, recipe());
  const std::vector<float> before = values(*m);
  const ClipScore s = erd.score(set);
  EXPECT_EQ(values(*m), before);
  EXPECT_GT(s.loss, 0.0);
  EXPECT_GE(s.pck, 0.0);
  EXPECT_LE(s.pck, 1.0);
  EXPECT_EQ(erd.score(set).loss, s.loss);
  models::TwoScalePoseCnn pf(14, 64, {4, 6, 6, 6, 6});
  Rng rng(2);
  pf.init(rng);
  PoseTrainConfig pc;
  pc.batch = 4;  // 6 crops: a batch of 4 and one of 2
  PoseTrainer pose(pf, d, pc);
  const ClipScore p = pose.score(set);
  const float* all = pf.forward(set.fine.data(), set.coarse.data(), 6);
  const std::vector<float> maps(all, all + 6 * 14 * 16);
  EXPECT_NEAR(p.loss, pf.loss(set.maps.data()), 1e-9 * p.loss);
  EXPECT_EQ(p.pck,
            static_cast<double>(pck_hits(maps.data(), set, 0, 6, 4, kSelectionRadius)) / 84.0);
}

// A forecaster started from a labeller file holds every weight of the labeller at step 0; a
// forecaster file, or a labeller of another architecture, is refused.
TEST_F(SyntheticVideo, AForecasterStartsAsTheLabellerFileItIsGiven) {
  const models::VideoErdConfig c = tiny(3);
  auto labeller = model(c);
  const auto path = tmp_.path() / "label.safetensors";
  save_video_erd(path, *labeller, {nullptr, 0, ""});
  const VideoErdStart start = start_video_erd(c, path.string(), 9);
  EXPECT_EQ(start.init, "labeller");
  EXPECT_EQ(values(*start.model), values(*labeller));
  models::VideoErdConfig other = c;
  other.hidden = 7;
  EXPECT_TRUE(erd::testing::throws_error([&] { start_video_erd(other, path.string(), 9); },
                                         ErrorKind::kInvalidArgument, "is a labeller of"));
  const auto forecaster = tmp_.path() / "forecast.safetensors";
  save_video_erd(forecaster, *labeller, {nullptr, 10, ""});
  EXPECT_TRUE(erd::testing::throws_error([&] { start_video_erd(c, forecaster.string(), 9); },
                                         ErrorKind::kInvalidArgument, "is a forecaster"));
  // The new options survive the file: the reduction and the context.
  models::VideoErdConfig nc = c;
  nc.no_context = true;
  auto control = model(nc);
  save_video_erd(path, *control, {nullptr, 0, ""});
  EXPECT_EQ(load_video_erd(path).model->config(), nc);
}

}  // namespace
}  // namespace erd::train
