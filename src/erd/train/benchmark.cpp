#include "erd/train/benchmark.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "erd/nn/optim.h"
#include "erd/nn/precision.h"

namespace erd::train {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double forward_flops(const models::ErdConfig& c, Index rows) {
  double macs = 0;
  Index in = c.input_dims;
  for (const auto& d : c.encoder) {
    macs += static_cast<double>(in) * d.size;
    in = d.size;
  }
  const Index stack_in = in;
  Index prev = 0, out = 0;
  for (std::size_t k = 0; k < c.lstm.size(); ++k) {
    const Index H = c.lstm[k];
    const Index layer_in = k == 0 ? stack_in : prev + (c.skip_input ? stack_in : 0);
    macs += 4.0 * H * (layer_in + H);
    prev = H;
    out += H;
  }
  in = c.skip_output ? out : c.lstm.back();
  for (const auto& d : c.decoder) {
    macs += static_cast<double>(in) * d.size;
    in = d.size;
  }
  macs += static_cast<double>(in) * c.input_dims;
  return 2.0 * macs * static_cast<double>(rows);
}

BenchResult benchmark_model(const models::ErdConfig& config, Index batch, Index seq, int steps) {
  models::ErdModel model(config);
  Rng rng(1);
  model.init(rng);
  const Index D = config.input_dims;
  std::vector<float> x(static_cast<std::size_t>(seq * batch * D)), y(x.size());
  for (auto& v : x) v = static_cast<float>(rng.normal());
  for (auto& v : y) v = static_cast<float>(rng.normal());
  nn::SgdMomentum sgd;
  std::vector<double> train;
  for (int s = 0; s < steps + 1; ++s) {  // the first step warms up (allocation, caches)
    const auto t0 = std::chrono::steady_clock::now();
    {  // as train::Trainer::step: one BF16 copy of the weights a step, inside the timing
      const nn::Bf16Weights bf16(model.params().params());
      model.forward(x.data(), seq, batch);
      model.loss(y.data());
      model.params().zero_grads();
      model.backward();
    }
    nn::clip_global_norm(model.params().grads(), 25.0);
    sgd.step(model.params().params(), model.params().grads(), 1e-4);
    if (s > 0) train.push_back(seconds_since(t0));
  }
  // Generation: a 1-frame prefix, then timed single-frame steps.
  const Frames prefix(1, D, std::vector<float>(x.begin(), x.begin() + D));
  model.generate(prefix, 2);
  // A generation converts the weights to BF16 once, not once a frame: outside the timing.
  const nn::Bf16Weights bf16(model.params().params());
  std::vector<double> gen;
  for (int s = 0; s < 20; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    model.generate(prefix, 2);  // the prefix step plus one fed-back step
    gen.push_back(seconds_since(t0) * 1e3 / 2.0);
  }
  return {median(train), median(gen), 3.0 * forward_flops(config, seq * batch) / 1e9};
}

}  // namespace erd::train
