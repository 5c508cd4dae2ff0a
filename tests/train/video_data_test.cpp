#include "erd/train/video_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

TEST(VideoData, EveryJointPeaksInTheCellItProjectsToOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const VideoData d(data::H36mDataset(dir), {5}, {"walking"}, 3, quiet);
  ASSERT_EQ(d.sequences(), 2);
  std::vector<float> fine(3 * 64 * 64), coarse(3 * 32 * 32), maps(14 * 144);
  for (int camera : {1, 4}) {
    const VideoSample s =
        d.render(0, camera, 300, {64, 0.0, 12}, fine.data(), coarse.data(), maps.data());
    ASSERT_EQ(s.joints.size(), 14u);
    EXPECT_GT(s.normaliser, 10.0);
    for (Index k = 0; k < 14; ++k) {
      const Eigen::Vector2d peak = video::map_argmax(maps.data() + k * 144, 12, s.box);
      EXPECT_EQ(peak, video::cell_centre(s.joints[static_cast<std::size_t>(k)], s.box, 12)) << k;
    }
    // Images in [-0.5, 0.5], and the same sample renders the same twice.
    EXPECT_LE(*std::max_element(fine.begin(), fine.end()), 0.5f);
    EXPECT_GE(*std::min_element(fine.begin(), fine.end()), -0.5f);
    std::vector<float> again(fine.size());
    d.render(0, camera, 300, {64, 0.0, 12}, again.data(), nullptr, nullptr);
    EXPECT_EQ(again, fine);
  }
  // Jitter moves the box but keeps the targets on the joints.
  const VideoSample j = d.render(1, 2, 10, {64, 0.05, 12}, nullptr, nullptr, maps.data());
  const VideoSample n = d.render(1, 2, 10, {64, 0.0, 12}, nullptr, nullptr, nullptr);
  EXPECT_NE(j.box.x0, n.box.x0);
  EXPECT_EQ(video::map_argmax(maps.data(), 12, j.box), video::cell_centre(j.joints[0], j.box, 12));
}

// FNV-1a over the bits of the floats.
std::uint64_t checksum(const std::vector<float>& v) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const float f : v) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    for (int k = 0; k < 4; ++k) h = (h ^ ((bits >> (8 * k)) & 0xff)) * 0x100000001b3ULL;
  }
  return h;
}

// Taken before the options of video::RenderOptions existed: without them the samples, which
// the shipped models were trained and scored on, stay the same to the bit.
TEST(VideoData, TheDefaultSamplesAreUnchangedOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const VideoData d(data::H36mDataset(dir), {5}, {"sitting"}, 3, quiet);
  std::vector<float> fine(3 * 48 * 48), coarse(3 * 24 * 24), maps(14 * 144);
  const VideoSample s = d.render(1, 2, 400, {48, 0.0, 12}, fine.data(), coarse.data(), maps.data());
  std::vector<float> geometry;
  for (const auto& p : s.joints)
    geometry.insert(geometry.end(), {static_cast<float>(p.x()), static_cast<float>(p.y())});
  EXPECT_EQ(checksum(fine), 0x4e542d7d82b08c9cULL);
  EXPECT_EQ(checksum(coarse), 0xfaabf3af802ce796ULL);
  EXPECT_EQ(checksum(maps), 0x8b651bcd25ebc2fcULL);
  EXPECT_EQ(checksum(geometry), 0x6eb1a25057171363ULL);
  EXPECT_TRUE(d.furniture(1).empty());
}

// Each option changes the samples, and the targets follow the body: with scaled bones the maps
// peak where the scaled joints project, and the 2-D limbs change length; the seated sequence
// gets furniture; the tracker's box is its own, repeatable per seed.
TEST(VideoData, TheRenderOptionsChangeTheSamplesConsistentlyOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const data::H36mDataset dataset(dir);
  const VideoData plain(dataset, {5}, {"sitting"}, 3, quiet);
  std::vector<float> fine(3 * 48 * 48), other(fine.size()), maps(14 * 144);
  const RenderSpec spec{48, 0.0, 12};
  const VideoSample p = plain.render(1, 2, 400, spec, fine.data(), nullptr, nullptr);

  video::RenderOptions bones;
  bones.bone_scale = 0.08;
  const VideoData scaled(dataset, {5}, {"sitting"}, 3, quiet, bones);
  const VideoSample s = scaled.render(1, 2, 400, spec, other.data(), nullptr, maps.data());
  EXPECT_NE(other, fine);
  for (Index k = 0; k < 14; ++k)
    EXPECT_EQ(video::map_argmax(maps.data() + k * 144, 12, s.box),
              video::cell_centre(s.joints[static_cast<std::size_t>(k)], s.box, 12));
  const auto shin = [](const VideoSample& v) {
    return (v.joints[10] - v.joints[12]).norm();
  };  // L knee - L ankle
  EXPECT_GT(std::abs(shin(s) / shin(p) - 1.0), 0.002);
  EXPECT_LT(std::abs(shin(s) / shin(p) - 1.0), 0.2);

  video::RenderOptions furniture;
  furniture.furniture = true;
  const VideoData furnished(dataset, {5}, {"sitting"}, 3, quiet, furniture);
  EXPECT_FALSE(furnished.furniture(1).empty());
  const VideoSample f = furnished.render(1, 2, 400, spec, other.data(), nullptr, nullptr);
  EXPECT_NE(other, fine);
  EXPECT_EQ(f.joints, p.joints);  // furniture hides joints but moves none

  video::RenderOptions tracker;
  tracker.tracker_box = true;
  const VideoData tracked(dataset, {5}, {"sitting"}, 3, quiet, tracker);
  const VideoSample t = tracked.render(1, 2, 400, spec, nullptr, nullptr, nullptr);
  EXPECT_EQ(t.joints, p.joints);
  EXPECT_NE(t.box.x0, p.box.x0);
  EXPECT_EQ(tracked.render(1, 2, 400, spec, nullptr, nullptr, nullptr).box.x0, t.box.x0);
  const VideoData reseeded(dataset, {5}, {"sitting"}, 4, quiet, tracker);
  EXPECT_NE(reseeded.render(1, 2, 400, spec, nullptr, nullptr, nullptr).box.x0, t.box.x0);
}

TEST(PoseTrainer, AResumedRunContinuesExactlyOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const VideoData d(data::H36mDataset(dir), {1}, {"walking"}, 1, quiet);
  PoseTrainConfig c;
  c.batch = 2;
  c.iterations = 4;
  auto fresh = [] {
    auto m = std::make_unique<models::TwoScalePoseCnn>(14, 48, std::array<Index, 5>{4, 4, 4, 4, 4});
    Rng init(5);
    m->init(init);
    return m;
  };
  auto a = fresh();
  PoseTrainer ta(*a, d, c);
  std::vector<double> losses;
  while (!ta.done()) losses.push_back(ta.step().loss);
  erd::testing::TempDir tmp;
  auto b = fresh();
  {
    PoseTrainConfig half = c;
    half.iterations = 2;
    PoseTrainer tb(*b, d, half);
    tb.step();
    tb.step();
    save_pose_model(tmp.path() / "ck.safetensors", *b, {&tb, ""});
  }
  PoseFile f = load_pose_model(tmp.path() / "ck.safetensors");
  ASSERT_TRUE(f.train_config.has_value());
  EXPECT_EQ(f.iteration, 2);
  PoseTrainConfig rest = *f.train_config;
  rest.iterations = 4;
  PoseTrainer tr(*f.model, d, rest);
  tr.restore(f.iteration, std::move(f.adam));
  EXPECT_EQ(tr.step().loss, losses[2]);
  EXPECT_EQ(tr.step().loss, losses[3]);
  const auto pa = a->params().params(), pb = f.model->params().params();
  EXPECT_TRUE(std::equal(pa.begin(), pa.end(), pb.begin()));
}

TEST(VideoErdTrainer, ASmallDataPoolCutsEveryClipFromItsFixedVideosOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const VideoData d(data::H36mDataset(dir), {1}, {"walking", "eating"}, 1, quiet);
  models::VideoErd model(models::VideoErdConfig{14, 64, {4, 4, 4, 4, 4}, 8, 8});
  VideoErdTrainConfig c;
  c.batch = 3;
  c.steps = 10;
  c.pool = 2;
  c.pool_frames = 30;
  const VideoErdTrainer pooled(model, d, c);
  // Every clip lies inside one of two 30-frame videos: at most two (sequence, camera) pairs,
  // and the starts of each pair within 30 - 10 frames of each other.
  std::map<std::pair<Index, int>, std::pair<Index, Index>> spans;  // first and last start
  for (long long it = 0; it < 40; ++it) {
    for (const ClipPick& p : pooled.picks(it)) {
      auto [at, fresh] = spans.try_emplace({p.sequence, p.camera}, p.start, p.start);
      at->second = {std::min(at->second.first, p.start), std::max(at->second.second, p.start)};
    }
  }
  EXPECT_LE(spans.size(), 2u);
  for (const auto& [video, span] : spans) EXPECT_LE(span.second - span.first, 20) << video.first;
  // Without a pool the clips come from anywhere: far more than two videos in 40 steps.
  c.pool = 0;
  const VideoErdTrainer anywhere(model, d, c);
  std::set<std::pair<Index, int>> seen;
  for (long long it = 0; it < 40; ++it)
    for (const ClipPick& p : anywhere.picks(it)) seen.insert({p.sequence, p.camera});
  EXPECT_GT(seen.size(), 4u);
  // A video shorter than a clip is refused.
  c.pool = 2;
  c.pool_frames = 9;
  EXPECT_THROW(VideoErdTrainer(model, d, c), Error);
}

// Whether `length` frames from `first` of a camera's sequence lie inside one of the videos
// (each `frames` long from its start).
bool inside_a_video(const std::vector<ClipPick>& videos, Index frames, Index sequence, int camera,
                    Index first, Index length) {
  return std::any_of(videos.begin(), videos.end(), [&](const ClipPick& v) {
    return v.sequence == sequence && v.camera == camera && first >= v.start &&
           first + length <= v.start + frames;
  });
}

// The PF of the small-data run sees the frames of the same videos as the ERD of its seed.
TEST(PoseTrainer, ASmallDataPoolTakesEveryCropFromTheErdsVideosOnRealData) {
  ERD_REQUIRE_DATA(dir);
  NullProgress quiet;
  const VideoData d(data::H36mDataset(dir), {1}, {"walking", "eating"}, 1, quiet);
  models::TwoScalePoseCnn model(14, 64);
  PoseTrainConfig c;
  c.batch = 8;
  c.pool = 3;
  c.pool_frames = 30;
  c.seed = 4;
  const PoseTrainer pooled(model, d, c);
  const std::vector<ClipPick> videos = small_data_videos(d, 3, 30, 4);
  std::set<std::pair<Index, Index>> frames;
  for (long long it = 0; it < 30; ++it) {
    for (const CropPick& p : pooled.picks(it)) {
      EXPECT_TRUE(inside_a_video(videos, 30, p.sequence, p.camera, p.frame, 1))
          << p.sequence << " " << p.camera << " " << p.frame;
      frames.insert({p.sequence, p.frame});
    }
  }
  EXPECT_GT(frames.size(), 30u);  // many frames of the videos, not a few
  // The ERD of the same seed draws the same videos.
  models::VideoErd erd(models::VideoErdConfig{14, 64, {4, 4, 4, 4, 4}, 8, 8});
  VideoErdTrainConfig e;
  e.batch = 4;
  e.steps = 10;
  e.pool = 3;
  e.pool_frames = 30;
  e.seed = 4;
  for (const ClipPick& p : VideoErdTrainer(erd, d, e).picks(0))
    EXPECT_TRUE(inside_a_video(videos, 30, p.sequence, p.camera, p.start, 10)) << p.start;
}

}  // namespace
}  // namespace erd::train
