// The whole-model reference test of the all-MLP model: tiny models with and without DCT,
// layer norm and residual output must give PyTorch's prediction, loss and parameter
// gradients (fixture written by tools/reference/mlp_torch.py from autograd in float64).
#include <cmath>

#include <gtest/gtest.h>

#include "erd/io/safetensors.h"
#include "erd/models/motion_mlp.h"

namespace erd::models {
namespace {

void expect_close(const std::string& what, std::span<const float> ours,
                  const std::vector<float>& ref, double rel) {
  ASSERT_EQ(ours.size(), ref.size()) << what;
  for (std::size_t i = 0; i < ref.size(); ++i)
    EXPECT_NEAR(ours[i], ref[i], 1e-6 + rel * std::abs(ref[i])) << what << "[" << i << "]";
}

TEST(MotionMlpTorchReference, PredictionLossAndAllGradientsMatchPyTorch) {
  const io::Safetensors fx = io::read_safetensors(
      std::string(ERD_SOURCE_DIR) + "/tests/fixtures/mlp_torch_reference.safetensors");
  for (const std::string name : {"full", "plain"}) {
    MotionMlpConfig c;
    c.dims = 3;
    c.observed = 6;
    c.predicted = 3;
    c.blocks = 2;
    const bool full = name == "full";
    c.dct = c.layer_norm = c.residual_output = full;
    c.velocity_weight = full ? 1.0 : 0.5;
    MotionMlp model(c);
    auto& ps = model.params();
    Index in_fixture = 0;
    for (const auto& t : fx.tensors) in_fixture += t.name.rfind(name + "/param/", 0) == 0;
    ASSERT_EQ(in_fixture, static_cast<Index>(ps.entries().size())) << name;
    for (Index h = 0; h < static_cast<Index>(ps.entries().size()); ++h) {
      const auto& e = ps.entry(h);
      const std::vector<float> v = fx.at(name + "/param/" + e.name).as_f32();
      ASSERT_EQ(static_cast<Index>(v.size()), e.size) << e.name;
      std::copy(v.begin(), v.end(), ps.param(h));
    }
    const std::vector<float> x = fx.at(name + "/x").as_f32();
    const std::vector<float> target = fx.at(name + "/target").as_f32();
    const float* pred = model.forward(x.data(), 2);
    const std::vector<float> ref = fx.at(name + "/output").as_f32();
    expect_close(name + " output", {pred, ref.size()}, ref, 1e-5);
    const double loss = model.loss(target.data());
    EXPECT_NEAR(loss, fx.at(name + "/loss").as_f32()[0], 1e-5 * std::abs(loss)) << name;
    ps.zero_grads();
    model.backward();
    for (Index h = 0; h < static_cast<Index>(ps.entries().size()); ++h) {
      const auto& e = ps.entry(h);
      expect_close(name + " grad " + e.name,
                   {ps.grads().data() + e.offset, static_cast<std::size_t>(e.size)},
                   fx.at(name + "/grad/" + e.name).as_f32(), 1e-4);
    }
  }
}

}  // namespace
}  // namespace erd::models
