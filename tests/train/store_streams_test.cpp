#include "erd/train/store_streams.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/train/mlp_training.h"
#include "erd/train/trainer.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

using erd::testing::TempDir;

// Streams with 5 dims: dim 3 constant (ignored by the statistics), the others moving.
std::vector<Frames> raw_streams() {
  std::vector<Frames> out;
  for (Index s = 0; s < 4; ++s) {
    Frames f(40 + 7 * s, 5);
    for (Index t = 0; t < f.rows(); ++t) {
      for (Index d = 0; d < 5; ++d)
        f(t, d) = d == 3 ? 2.0f : 3.0f * std::sin(0.2f * t + s + 0.7f * d) + static_cast<float>(d);
    }
    out.push_back(std::move(f));
  }
  return out;
}

std::shared_ptr<const io::MotionStore> make_store(const std::filesystem::path& dir,
                                                  const std::vector<Frames>& streams) {
  io::MotionStoreWriter w(dir, {25.0, 5, ""});
  data::RunningMoments m;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    w.add({"s" + std::to_string(s), "s.bvh", io::StoreSplit::kTrain, 0, 0}, streams[s]);
    m.add(streams[s]);
  }
  w.finish(m.mean(), m.std());
  return std::make_shared<const io::MotionStore>(dir);
}

TEST(StoreStreams, ReadNormalisedUsedDimsAsTheInMemoryPathComputesThem) {
  TempDir tmp;
  const auto raw = raw_streams();
  const auto store = make_store(tmp.path() / "s", raw);
  const data::NormStats norm = store_norm_stats(*store);
  EXPECT_EQ(norm.used, (std::vector<Index>{0, 1, 2, 4}));
  const StoreStreams view(store, {0, 1, 2, 3}, norm.used, &norm);
  ASSERT_EQ(view.count(), 4);
  EXPECT_EQ(view.dims(), 4);
  EXPECT_EQ(view.frames(2), 54);
  const Frames expected = data::normalize(raw[2], norm);
  std::vector<float> rows(3 * 4);
  view.read(2, 10, 3, rows.data());
  for (Index t = 0; t < 3; ++t)
    for (Index k = 0; k < 4; ++k) EXPECT_EQ(rows[t * 4 + k], expected(10 + t, k));
  const StoreStreams raw_view(store, {1}, {4, 0}, nullptr);
  raw_view.read(0, 5, 1, rows.data());
  EXPECT_EQ(rows[0], raw[1](5, 4));
  EXPECT_EQ(rows[1], raw[1](5, 0));
  EXPECT_THROW(view.read(0, 38, 3, rows.data()), Error);
}

TEST(StoreStreams, TrainingFromTheStoreEqualsTrainingFromMemoryBitwise) {
  TempDir tmp;
  const auto raw = raw_streams();
  const auto store = make_store(tmp.path() / "s", raw);
  const data::NormStats norm = store_norm_stats(*store);
  std::vector<Frames> normalized;
  for (const Frames& f : raw) normalized.push_back(data::normalize(f, norm));

  models::ErdConfig c;
  c.input_dims = 4;
  c.encoder = {{8, true}};
  c.lstm = {8};
  c.decoder = {{6, true}};
  TrainConfig t;
  t.windows = {12, 2, 5};
  t.batch = 3;
  t.iterations = 5;
  t.noise = {{0, 0.0}, {2, 0.1}};
  auto losses = [&](std::shared_ptr<const data::Streams> streams) {
    models::ErdModel model(c);
    Rng init(3);
    model.init(init);
    Trainer trainer(model, std::move(streams), t);
    std::vector<double> out;
    while (!trainer.done()) out.push_back(trainer.step().loss);
    return out;
  };
  const auto from_memory = losses(std::make_shared<const data::MemoryStreams>(normalized));
  const auto from_store = losses(std::make_shared<const StoreStreams>(
      store, std::vector<Index>{0, 1, 2, 3}, norm.used, &norm));
  ASSERT_EQ(from_memory.size(), 5u);
  EXPECT_EQ(from_memory, from_store);
}

}  // namespace
}  // namespace erd::train
