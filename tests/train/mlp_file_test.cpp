// The MLP model file: single models and ensembles (erd.ensemble) written and read back,
// and what a reader refuses.
#include <algorithm>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/io/safetensors.h"
#include "erd/kinematics/positions.h"
#include "erd/train/mlp_training.h"
#include "erd/train/model_file.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

using erd::testing::TempDir;

models::MotionMlpConfig tiny() {
  models::MotionMlpConfig c;
  c.dims = 3;
  c.observed = 6;
  c.predicted = 3;
  c.blocks = 2;
  return c;
}

data::NormStats norm_of(Index dims) {
  data::NormStats n;
  n.mean = {0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.2, 0.3};
  n.std = std::vector<double>(n.mean.size(), 1.0);
  for (Index d = 0; d < dims; ++d) n.used.push_back(6 + d);
  for (Index d = 0; d < 6; ++d) n.ignored.push_back(d);
  return n;
}

std::unique_ptr<models::MotionMlp> random_model(std::uint64_t seed) {
  auto m = std::make_unique<models::MotionMlp>(tiny());
  Rng rng(seed);
  for (float& p : m->params().params()) p = static_cast<float>(rng.uniform(-0.3, 0.3));
  return m;
}

// An optimiser state saved for the parameters in one order refuses to resume into another
// order of the same sizes (the moments would land on the wrong parameters), naming both
// layouts; a state saved before the layout was recorded is not checked.
TEST(TrainState, AnotherParameterOrderRefusesToResume) {
  nn::ParamStore ab, ba;
  ab.add("a", {2});
  ab.add("b", {3});
  ab.finalize();
  ba.add("b", {3});
  ba.add("a", {2});
  ba.finalize();
  EXPECT_NE(ab.layout(), ba.layout());
  EXPECT_EQ(ab.layout().size(), 16u);
  nn::Adam adam;
  adam.t = 7;
  adam.m.assign(5, 0.5f);
  adam.v.assign(5, 0.25f);
  io::Safetensors st;
  add_adam_train_state(st, 12, adam, ab);
  nn::Adam back;
  EXPECT_EQ(read_adam_train_state(st, back, ab, "x.safetensors"), 12);
  EXPECT_EQ(back.t, 7);
  try {
    read_adam_train_state(st, back, ba, "x.safetensors");
    ADD_FAILURE() << "resumed into another parameter order";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("x.safetensors: its optimiser state was saved for the "
                                         "parameters in another order (layout " +
                                         ab.layout() + "; this build's is " + ba.layout()),
              std::string::npos)
        << e.what();
  }
  io::Safetensors old;
  old.metadata.emplace_back("erd.train_state", R"({"iteration":3,"adam_t":3})");
  EXPECT_EQ(read_adam_train_state(old, back, ba, "old.safetensors"), 3);
}

TEST(MlpFile, EnsembleRoundTripsItsMembersInOrder) {
  TempDir tmp;
  const auto a = random_model(1), b = random_model(2), c = random_model(3);
  const models::MotionMlp* members[] = {a.get(), b.get(), c.get()};
  const auto path = tmp.path() / "ensemble.safetensors";
  save_mlp_ensemble(path, members, norm_of(3), R"({"actions":"all"})", io::DType::kF32);
  const MlpFile f = load_mlp(path);
  ASSERT_EQ(f.models.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const std::span<const float> want = members[k]->params().params();
    const std::span<const float> got = f.models[k]->params().params();
    EXPECT_TRUE(std::equal(want.begin(), want.end(), got.begin(), got.end())) << "member " << k;
  }
  EXPECT_FALSE(f.train_config.has_value());
  EXPECT_EQ(f.provenance, R"({"actions":"all"})");
  EXPECT_EQ(io::read_safetensors(path).meta("erd.ensemble"), std::optional<std::string>("3"));
  // Its prediction: the members' mean pass by pass on the predicted dims, the training mean
  // in the others.
  Frames observed(8, 9);
  for (Index t = 0; t < 8; ++t)
    for (Index d = 0; d < 9; ++d) observed(t, d) = 0.1f * static_cast<float>(t + d);
  const Frames got = mlp_predict(f.members(), f.norm, observed, 5);
  const Frames want = models::generate_mean(f.members(), select_dims(observed, f.norm.used), 5);
  ASSERT_EQ(got.rows(), 5);
  ASSERT_EQ(got.cols(), 9);
  for (Index t = 0; t < 5; ++t) {
    EXPECT_FLOAT_EQ(got(t, 0), 0.5f);
    for (Index k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(got(t, 6 + k), want(t, k));
  }
}

// A position model (models/motion_mlp.h MlpSpace) keeps its space through its file, reads
// the observed frames as the 22 joints' positions in metres and predicts all 32 in mm.
TEST(MlpFile, PositionModelRoundTripsAndPredictsJointPositions) {
  models::MotionMlpConfig c = tiny();
  c.space = models::MlpSpace::kPositions;
  c.dims = 66;
  models::MotionMlp m(c);
  Rng rng(2);
  m.init(rng);
  data::NormStats norm;
  norm.mean.assign(99, 0.0);
  norm.std.assign(99, 1.0);
  for (Index d = 6; d < 99; ++d) norm.used.push_back(d);
  for (Index d = 0; d < 6; ++d) norm.ignored.push_back(d);
  TempDir dir;
  save_mlp(dir.path() / "p.safetensors", m, norm, {});
  MlpFile back = load_mlp(dir.path() / "p.safetensors");
  EXPECT_EQ(back.model().config().space, models::MlpSpace::kPositions);
  Frames observed(8, 99, erd::testing::random_floats(8 * 99, 3, 0.5f));
  const Frames x = mlp_values(c, norm, observed);
  ASSERT_EQ(x.cols(), 66);
  const Frames mm = kinematics::root_relative_positions(observed);
  EXPECT_NEAR(x(7, 0), mm(7, 3 * kinematics::kPredictedJoints[0]) * 1e-3, 1e-6);
  const Frames future = mlp_predict(back.model(), norm, observed, 4);
  ASSERT_EQ(future.cols(), kinematics::kPositionDims);
  // The near-zero initial output FC repeats the last observed frame's positions.
  EXPECT_NEAR(future(3, 3 * 15 + 1), mm(7, 3 * 15 + 1), 1e-2);
}

TEST(MlpFile, PredictRefusesFramesOfAnotherWidth) {
  const auto m = random_model(1);
  EXPECT_TRUE(erd::testing::throws_error([&] { mlp_predict(*m, norm_of(3), Frames(8, 8), 5); },
                                         ErrorKind::kShape,
                                         "mlp_predict: frames have 8 dims, the statistics 9"));
}

TEST(MlpFile, EnsembleRefusesDifferentConfigurationsAndBadCounts) {
  TempDir tmp;
  const auto a = random_model(1);
  models::MotionMlpConfig other = tiny();
  other.blocks = 1;
  const models::MotionMlp b(other);
  const models::MotionMlp* mixed[] = {a.get(), &b};
  EXPECT_THROW(
      save_mlp_ensemble(tmp.path() / "x.safetensors", mixed, norm_of(3), "", io::DType::kF32),
      Error);
  const models::MotionMlp* alone[] = {a.get()};
  EXPECT_THROW(
      save_mlp_ensemble(tmp.path() / "x.safetensors", alone, norm_of(3), "", io::DType::kF32),
      Error);
  // A file that claims more members than it holds, or a single one, is refused by name.
  const auto c = random_model(2);
  const models::MotionMlp* two[] = {a.get(), c.get()};
  const auto path = tmp.path() / "two.safetensors";
  save_mlp_ensemble(path, two, norm_of(3), "", io::DType::kF16);
  io::Safetensors st = io::read_safetensors(path);
  for (const char* count : {"3", "1", "x"}) {
    io::Safetensors bad = st;
    for (auto& [k, v] : bad.metadata)
      if (k == "erd.ensemble") v = count;
    try {
      load_mlp(bad, "bad.safetensors");
      ADD_FAILURE() << "erd.ensemble = " << count << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.safetensors"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(load_mlp(st, "two.safetensors").models.size(), 2u);
}

}  // namespace
}  // namespace erd::train
