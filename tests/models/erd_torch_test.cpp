// The whole-model reference test: tiny ERD, ERD-GMM and LSTM-3LR networks must give
// PyTorch's outputs, loss and parameter gradients (fixture written by
// tools/reference/erd_torch.py from autograd in float64; layout and gate order i, f, g, o
// documented there and in nn/lstm.h).
#include <cmath>

#include <gtest/gtest.h>

#include "erd/io/safetensors.h"
#include "erd/models/erd.h"

namespace erd::models {
namespace {

ErdConfig tiny(const std::string& name) {
  ErdConfig c;
  c.name = name;
  c.input_dims = 4;
  if (name == "lstm3lr") {
    c.encoder = {};
    c.lstm = {4, 3, 5};
    c.decoder = {};
  } else {
    c.encoder = {{6, true}, {5, false}};
    c.lstm = {4, 3};
    c.decoder = {{5, true}, {4, true}};
  }
  if (name == "erd_gmm") {
    c.output = OutputKind::kGmm;
    c.gmm = {2, 1e-2};
  }
  return c;
}

// Float computation against a float64 reference rounded to float: a few float ulps per op
// through a depth of about ten ops.
void expect_close(const std::string& what, std::span<const float> ours,
                  const std::vector<float>& ref, double rel) {
  ASSERT_EQ(ours.size(), ref.size()) << what;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_NEAR(ours[i], ref[i], 1e-6 + rel * std::abs(ref[i])) << what << "[" << i << "]";
  }
}

TEST(ErdTorchReference, OutputsLossAndAllGradientsMatchPyTorch) {
  const io::Safetensors fx = io::read_safetensors(
      std::string(ERD_SOURCE_DIR) + "/tests/fixtures/erd_torch_reference.safetensors");
  for (const std::string name : {"erd", "erd_gmm", "lstm3lr"}) {
    ErdModel model(tiny(name));
    auto& ps = model.params();
    // Every parameter of the model is in the fixture and vice versa.
    Index loaded = 0;
    for (Index h = 0; h < static_cast<Index>(ps.entries().size()); ++h) {
      const auto& e = ps.entry(h);
      const std::vector<float> v = fx.at(name + "/param/" + e.name).as_f32();
      ASSERT_EQ(static_cast<Index>(v.size()), e.size) << e.name;
      std::copy(v.begin(), v.end(), ps.param(h));
      ++loaded;
    }
    Index in_fixture = 0;
    for (const auto& t : fx.tensors) in_fixture += t.name.rfind(name + "/param/", 0) == 0;
    EXPECT_EQ(loaded, in_fixture) << name;

    const std::vector<float> x = fx.at(name + "/x").as_f32();
    const std::vector<float> target = fx.at(name + "/target").as_f32();
    const float* y = model.forward(x.data(), 3, 2);
    const std::vector<float> ref_y = fx.at(name + "/output").as_f32();
    expect_close(name + " output", {y, ref_y.size()}, ref_y, 1e-5);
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
