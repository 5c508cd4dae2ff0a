#include "erd/models/erd.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "erd/core/error.h"
#include "erd/nn/gemm.h"
#include "erd/nn/linear.h"
#include "erd/nn/lstm.h"
#include "erd/nn/precision.h"

namespace erd::models {
namespace {

// Copies rows of a [R, a] and a [R, b] matrix side by side into [R, a + b].
void concat_rows(const float* left, Index a, const float* right, Index b, Index rows, float* out) {
  for (Index r = 0; r < rows; ++r) {
    std::memcpy(out + r * (a + b), left + r * a, sizeof(float) * a);
    std::memcpy(out + r * (a + b) + a, right + r * b, sizeof(float) * b);
  }
}

// The inverse for gradients: adds the two column blocks of [R, a + b] into [R, a] and [R, b]
// (either may be nullptr when nobody wants it).
void split_rows_add(const float* in, Index a, Index b, Index rows, float* left, float* right) {
  for (Index r = 0; r < rows; ++r) {
    const float* row = in + r * (a + b);
    if (left) {
      for (Index j = 0; j < a; ++j) left[r * a + j] += row[j];
    }
    if (right) {
      for (Index j = 0; j < b; ++j) right[r * b + j] += row[a + j];
    }
  }
}

void zero(FloatBuffer& v) { std::fill(v.begin(), v.end(), 0.0f); }

}  // namespace

ErdConfig erd_paper_config(Index input_dims) {
  ErdConfig c;
  c.name = "erd";
  c.input_dims = input_dims;
  return c;
}

ErdConfig lstm3lr_paper_config(Index input_dims) {
  // docs/spec/protocol.md 7.2: no encoder layer (x goes straight into the LSTMs), three layers of
  // 1000 with skip input and output, one linear output layer.
  ErdConfig c;
  c.name = "lstm3lr";
  c.input_dims = input_dims;
  c.encoder = {};
  c.lstm = {1000, 1000, 1000};
  c.decoder = {};
  return c;
}

ErdModel::ErdModel(ErdConfig config, Index max_parameters) : config_(std::move(config)) {
  ERD_CHECK(config_.input_dims > 0, ErrorKind::kInvalidArgument, "ERD: input_dims must be > 0");
  ERD_CHECK(!config_.lstm.empty(), ErrorKind::kInvalidArgument,
            "ERD: needs at least one LSTM layer");
  Index in = config_.input_dims;
  auto add_dense = [&](std::vector<Dense>& layers, const std::string& prefix,
                       const std::vector<DenseSpec>& specs) {
    for (std::size_t k = 0; k < specs.size(); ++k) {
      ERD_CHECK(specs[k].size > 0, ErrorKind::kInvalidArgument, "ERD: ", prefix, " layer ", k,
                " has size 0");
      Dense d{in, specs[k].size, specs[k].relu, 0, 0, {}, {}};
      d.w = params_.add(prefix + "." + std::to_string(k) + ".weight", {d.out, d.in});
      d.b = params_.add(prefix + "." + std::to_string(k) + ".bias", {d.out});
      layers.push_back(std::move(d));
      in = specs[k].size;
    }
  };
  add_dense(encoder_, "encoder", config_.encoder);
  stack_in_dims_ = in;
  Index prev_h = 0;
  for (std::size_t k = 0; k < config_.lstm.size(); ++k) {
    const Index H = config_.lstm[k];
    ERD_CHECK(H > 0, ErrorKind::kInvalidArgument, "ERD: LSTM layer ", k, " has size 0");
    const Index layer_in =
        k == 0 ? stack_in_dims_ : prev_h + (config_.skip_input ? stack_in_dims_ : 0);
    const std::string s = std::to_string(k);
    Lstm l;
    l.in = layer_in;
    l.hidden = H;
    l.w_ih = params_.add("lstm.weight_ih_l" + s, {4 * H, layer_in});
    l.w_hh = params_.add("lstm.weight_hh_l" + s, {4 * H, H});
    l.b = params_.add("lstm.bias_ih_l" + s, {4 * H});
    l.peep = config_.peepholes ? params_.add("lstm.peephole_l" + s, {3 * H}) : -1;
    lstm_.push_back(std::move(l));
    prev_h = H;
  }
  stack_out_dims_ = 0;
  if (config_.skip_output) {
    for (Index H : config_.lstm) stack_out_dims_ += H;
  } else {
    stack_out_dims_ = config_.lstm.back();
  }
  in = stack_out_dims_;
  add_dense(decoder_, "decoder", config_.decoder);
  out_layer_ = Dense{in, output_dims(), false, 0, 0, {}, {}};
  out_layer_.w = params_.add("output.weight", {out_layer_.out, out_layer_.in});
  out_layer_.b = params_.add("output.bias", {out_layer_.out});
  ERD_CHECK(max_parameters < 0 || params_.size() <= max_parameters, ErrorKind::kParse,
            "ERD: the configuration has ", params_.size(), " parameters, more than the ",
            max_parameters, " values stored with it");
  params_.finalize();
}

Index ErdModel::output_dims() const {
  return config_.output == OutputKind::kGmm
             ? nn::gmm_output_size(config_.gmm.components, config_.input_dims)
             : config_.input_dims;
}

void ErdModel::init(Rng& rng) {
  for (Index h = 0; h < static_cast<Index>(params_.entries().size()); ++h) {
    const std::string& name = params_.entry(h).name;
    const bool bias = name.find("bias") != std::string::npos;
    if (bias) {
      std::fill(params_.param(h), params_.param(h) + params_.entry(h).size, 0.0f);
    } else {
      params_.init_uniform(h, config_.init_scale, rng);
    }
  }
}

void ErdModel::allocate(Index steps, Index batch) {
  steps_ = steps;
  batch_ = batch;
  const Index rows = steps * batch;
  if (rows <= capacity_) return;
  capacity_ = rows;
  auto size = [rows](FloatBuffer& v, Index cols) {
    v.resize(static_cast<std::size_t>(rows * cols));
  };
  for (auto* layers : {&encoder_, &decoder_}) {
    for (auto& d : *layers) {
      size(d.y, d.out);
      size(d.dy, d.out);
    }
  }
  size(out_layer_.y, out_layer_.out);
  size(dloss_, out_layer_.out);
  for (std::size_t k = 0; k < lstm_.size(); ++k) {
    Lstm& l = lstm_[k];
    if (k > 0 && config_.skip_input) {
      size(l.input, l.in);
      size(l.dinput, l.in);
    }
    size(l.gates, 4 * l.hidden);
    size(l.c, l.hidden);
    size(l.tanh_c, l.hidden);
    size(l.h, l.hidden);
    size(l.dh, l.hidden);
    l.scratch.resize(static_cast<std::size_t>(nn::lstm_scratch_size(steps, batch, l.hidden)));
  }
  if (config_.skip_output) {
    size(stack_out_, stack_out_dims_);
    size(dstack_out_, stack_out_dims_);
  }
}

void ErdModel::run_dense_forward(std::vector<Dense>& layers, const float* x, Index in, Index r0,
                                 Index nr) {
  for (auto& d : layers) {
    ERD_CHECK(d.in == in, ErrorKind::kInternal, "ERD: dense layer input mismatch");
    float* y = d.y.data() + r0 * d.out;
    nn::linear_forward(x + r0 * d.in, params_.param(d.w), params_.param(d.b), nr, d.in, d.out, y);
    if (d.relu) nn::relu_forward(y, nr * d.out, y);
    x = d.y.data();
    in = d.out;
  }
}

const float* ErdModel::lstm_input(std::size_t k, const float* stack_in, Index r0, Index nr) {
  if (k == 0) return stack_in;
  if (!config_.skip_input) return lstm_[k - 1].h.data();
  Lstm& l = lstm_[k];
  concat_rows(lstm_[k - 1].h.data() + r0 * lstm_[k - 1].hidden, lstm_[k - 1].hidden,
              stack_in + r0 * stack_in_dims_, stack_in_dims_, nr, l.input.data() + r0 * l.in);
  return l.input.data();
}

void ErdModel::forward_steps(Index t0, Index nt) {
  const Index B = batch_, r0 = t0 * B, nr = nt * B;
  run_dense_forward(encoder_, x_, config_.input_dims, r0, nr);
  const float* stack_in = encoder_.empty() ? x_ : encoder_.back().y.data();
  for (std::size_t k = 0; k < lstm_.size(); ++k) {
    Lstm& l = lstm_[k];
    const Index H = l.hidden;
    const nn::LstmParams<float> p{params_.param(l.w_ih), params_.param(l.w_hh), params_.param(l.b),
                                  l.peep >= 0 ? params_.param(l.peep) : nullptr};
    // The state the first of these steps starts from: the step before, or the carried one.
    const float* h0 = t0 > 0 ? l.h.data() + (r0 - B) * H : (use_state_ ? h0_[k].data() : nullptr);
    const float* c0 = t0 > 0 ? l.c.data() + (r0 - B) * H : (use_state_ ? c0_[k].data() : nullptr);
    const float* input = lstm_input(k, stack_in, r0, nr) + r0 * l.in;
    nn::lstm_forward(input, p, nt, B, l.in, H, h0, c0,
                     {l.gates.data() + r0 * 4 * H, l.c.data() + r0 * H, l.tanh_c.data() + r0 * H,
                      l.h.data() + r0 * H});
  }
  const float* stack_out = lstm_.back().h.data();
  if (config_.skip_output) {
    Index col = 0;
    for (const Lstm& l : lstm_) {
      for (Index r = r0; r < r0 + nr; ++r) {
        std::memcpy(stack_out_.data() + r * stack_out_dims_ + col, l.h.data() + r * l.hidden,
                    sizeof(float) * l.hidden);
      }
      col += l.hidden;
    }
    stack_out = stack_out_.data();
  }
  run_dense_forward(decoder_, stack_out, stack_out_dims_, r0, nr);
  const float* dec_out = decoder_.empty() ? stack_out : decoder_.back().y.data();
  nn::linear_forward(dec_out + r0 * out_layer_.in, params_.param(out_layer_.w),
                     params_.param(out_layer_.b), nr, out_layer_.in, out_layer_.out,
                     out_layer_.y.data() + r0 * out_layer_.out);
}

const float* ErdModel::forward(const float* x, Index steps, Index batch) {
  ERD_CHECK(steps > 0 && batch > 0, ErrorKind::kShape, "ERD forward: T = ", steps, ", B = ", batch);
  const nn::Bf16Weights bf16(params_.params());  // a no-op under F32 (nn/precision.h)
  allocate(steps, batch);
  x_ = x;
  feedback_.clear();
  forward_steps(0, steps);
  return out_layer_.y.data();
}

const float* ErdModel::forward_fed_back(const float* x, std::span<const char> feedback, Index steps,
                                        Index batch) {
  ERD_CHECK(steps > 0 && batch > 0, ErrorKind::kShape, "ERD forward: T = ", steps, ", B = ", batch);
  ERD_CHECK(config_.output == OutputKind::kEuclidean, ErrorKind::kInvalidArgument,
            "ERD: auto-conditioning feeds back output frames, which a GMM output is not");
  ERD_CHECK(static_cast<Index>(feedback.size()) == steps && feedback[0] == 0,
            ErrorKind::kInvalidArgument, "ERD forward_fed_back: ", feedback.size(),
            " feedback flags for ", steps, " steps (the first must be 0)");
  ERD_CHECK(!use_state_, ErrorKind::kInternal, "ERD forward_fed_back with a carried state");
  const nn::Bf16Weights bf16(params_.params());
  allocate(steps, batch);
  const Index D = config_.input_dims, rows = steps * batch;
  if (static_cast<Index>(xin_.size()) < rows * D) {
    xin_.resize(static_cast<std::size_t>(rows * D));
    dxin_.resize(static_cast<std::size_t>(rows * D));
  }
  std::copy(x, x + rows * D, xin_.begin());
  x_ = xin_.data();
  feedback_.assign(feedback.begin(), feedback.end());
  for (Index t = 0; t < steps; ++t) {
    if (feedback_[t]) {
      const float* previous = out_layer_.y.data() + (t - 1) * batch * D;
      std::copy(previous, previous + batch * D, xin_.begin() + t * batch * D);
    }
    forward_steps(t, 1);
  }
  return out_layer_.y.data();
}

double ErdModel::loss(const float* targets) {
  if (config_.output == OutputKind::kGmm) {
    return nn::gmm_loss(out_layer_.y.data(), targets, steps_, batch_, config_.input_dims,
                        config_.gmm, dloss_.data());
  }
  return nn::euclidean_loss(out_layer_.y.data(), targets, steps_, batch_, config_.input_dims,
                            dloss_.data());
}

void ErdModel::dense_backward_data(std::vector<Dense>& layers, float* dx_out, Index r0, Index nr) {
  for (Index k = static_cast<Index>(layers.size()) - 1; k >= 0; --k) {
    Dense& d = layers[k];
    float* dy = d.dy.data() + r0 * d.out;
    if (d.relu) {
      // Gradient with respect to the pre-activation: the mask of the ReLU output.
      const float* y = d.y.data() + r0 * d.out;
      for (Index i = 0; i < nr * d.out; ++i) {
        if (!(y[i] > 0.0f)) dy[i] = 0.0f;
      }
    }
    float* dx = k == 0 ? dx_out : layers[k - 1].dy.data();
    if (dx) {
      nn::linear_backward<float>(dy, nullptr, params_.param(d.w), nr, d.in, d.out, dx + r0 * d.in,
                                 nullptr, nullptr);
    }
  }
}

void ErdModel::dense_backward_weights(std::vector<Dense>& layers, const float* x) {
  const Index rows = steps_ * batch_;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    Dense& d = layers[k];
    const float* layer_in = k == 0 ? x : layers[k - 1].y.data();
    nn::linear_backward<float>(d.dy.data(), layer_in, nullptr, rows, d.in, d.out, nullptr,
                               params_.grad(d.w), params_.grad(d.b));
  }
}

void ErdModel::backward() {
  ERD_CHECK(x_ != nullptr, ErrorKind::kInternal, "ERD backward before forward");
  const nn::Bf16Weights bf16(params_.params());
  for (auto* layers : {&encoder_, &decoder_}) {
    for (auto& d : *layers) zero(d.dy);
  }
  for (auto& l : lstm_) {
    zero(l.dh);
    zero(l.dinput);
  }
  zero(dstack_out_);
  if (!feedback_.empty()) {
    backward_fed_back();
    return;
  }
  const Index rows = steps_ * batch_;

  // Output layer, then the decoder, down to the gradient of the LSTM stack's output.
  const float* stack_out = config_.skip_output ? stack_out_.data() : lstm_.back().h.data();
  float* dstack_out = config_.skip_output ? dstack_out_.data() : lstm_.back().dh.data();
  const float* dec_out = decoder_.empty() ? stack_out : decoder_.back().y.data();
  float* ddec_out = decoder_.empty() ? dstack_out : decoder_.back().dy.data();
  nn::linear_backward(dloss_.data(), dec_out, params_.param(out_layer_.w), rows, out_layer_.in,
                      out_layer_.out, ddec_out, params_.grad(out_layer_.w),
                      params_.grad(out_layer_.b));
  dense_backward_data(decoder_, dstack_out, 0, rows);
  dense_backward_weights(decoder_, stack_out);
  if (config_.skip_output) {
    Index col = 0;
    for (Lstm& l : lstm_) {
      for (Index r = 0; r < rows; ++r) {
        const float* src = dstack_out_.data() + r * stack_out_dims_ + col;
        float* dst = l.dh.data() + r * l.hidden;
        for (Index j = 0; j < l.hidden; ++j) dst[j] += src[j];
      }
      col += l.hidden;
    }
  }

  // The LSTM stack, top to bottom; skip inputs send part of each layer's input gradient
  // to the stack input.
  const float* stack_in = encoder_.empty() ? x_ : encoder_.back().y.data();
  // The encoder's output gradient is the stack input's (none without an encoder: x is data).
  float* dstack_in = encoder_.empty() ? nullptr : encoder_.back().dy.data();
  for (Index k = static_cast<Index>(lstm_.size()) - 1; k >= 0; --k) {
    Lstm& l = lstm_[k];
    const nn::LstmParams<float> p{params_.param(l.w_ih), params_.param(l.w_hh), params_.param(l.b),
                                  l.peep >= 0 ? params_.param(l.peep) : nullptr};
    const nn::LstmGrads<float> g{params_.grad(l.w_ih), params_.grad(l.w_hh), params_.grad(l.b),
                                 l.peep >= 0 ? params_.grad(l.peep) : nullptr};
    const float* input =
        k == 0 ? stack_in : (config_.skip_input ? l.input.data() : lstm_[k - 1].h.data());
    float* dinput = nullptr;
    if (k == 0) {
      dinput = dstack_in;
    } else {
      dinput = config_.skip_input ? l.dinput.data() : lstm_[k - 1].dh.data();
    }
    const float* h0 = use_state_ ? h0_[k].data() : nullptr;
    const float* c0 = use_state_ ? c0_[k].data() : nullptr;
    nn::lstm_backward(l.dh.data(), input, p, steps_, batch_, l.in, l.hidden, h0, c0,
                      {l.gates.data(), l.c.data(), l.tanh_c.data(), l.h.data()},
                      static_cast<float>(config_.recurrent_clip), config_.bptt_truncate,
                      l.scratch.data(), g, dinput);
    if (k > 0 && config_.skip_input) {
      split_rows_add(l.dinput.data(), lstm_[k - 1].hidden, stack_in_dims_, rows,
                     lstm_[k - 1].dh.data(), dstack_in);
    }
  }
  dense_backward_data(encoder_, nullptr, 0, rows);
  dense_backward_weights(encoder_, x_);
}

// Step-major: the gradient at step t's output includes what step t + 1's input sent back, so
// step t + 1 must be finished through every layer, down to its input, before step t starts.
// Only the data gradients go step by step; each weight gradient is one product over all rows
// at the end, as in backward().
void ErdModel::backward_fed_back() {
  const Index T = steps_, B = batch_, D = config_.input_dims, rows = T * B;
  std::fill(dxin_.begin(), dxin_.begin() + rows * D, 0.0f);
  const float* stack_out = config_.skip_output ? stack_out_.data() : lstm_.back().h.data();
  float* dstack_out = config_.skip_output ? dstack_out_.data() : lstm_.back().dh.data();
  const float* dec_out = decoder_.empty() ? stack_out : decoder_.back().y.data();
  float* ddec_out = decoder_.empty() ? dstack_out : decoder_.back().dy.data();
  const float* stack_in = encoder_.empty() ? x_ : encoder_.back().y.data();
  // Without an encoder the stack input is the input itself.
  float* dstack_in = encoder_.empty() ? dxin_.data() : encoder_.back().dy.data();
  const Index first = nn::lstm_first_kept_step(T, config_.bptt_truncate);
  auto lstm_params = [&](const Lstm& l) {
    return nn::LstmParams<float>{params_.param(l.w_ih), params_.param(l.w_hh), params_.param(l.b),
                                 l.peep >= 0 ? params_.param(l.peep) : nullptr};
  };
  auto lstm_grads = [&](const Lstm& l) {
    return nn::LstmGrads<float>{params_.grad(l.w_ih), params_.grad(l.w_hh), params_.grad(l.b),
                                l.peep >= 0 ? params_.grad(l.peep) : nullptr};
  };
  for (Lstm& l : lstm_) nn::lstm_backward_begin<float>(T, B, l.hidden, l.scratch.data());
  for (Index t = T - 1; t >= 0; --t) {
    const Index r0 = t * B;
    float* dout = dloss_.data() + r0 * D;
    if (t + 1 < T && feedback_[t + 1]) {
      const float* sent = dxin_.data() + (r0 + B) * D;
      for (Index i = 0; i < B * D; ++i) dout[i] += sent[i];
    }
    nn::linear_backward<float>(dout, nullptr, params_.param(out_layer_.w), B, out_layer_.in,
                               out_layer_.out, ddec_out + r0 * out_layer_.in, nullptr, nullptr);
    dense_backward_data(decoder_, dstack_out, r0, B);
    if (config_.skip_output) {
      Index col = 0;
      for (Lstm& l : lstm_) {
        for (Index r = r0; r < r0 + B; ++r) {
          const float* src = dstack_out_.data() + r * stack_out_dims_ + col;
          float* dst = l.dh.data() + r * l.hidden;
          for (Index j = 0; j < l.hidden; ++j) dst[j] += src[j];
        }
        col += l.hidden;
      }
    }
    if (t < first) continue;  // before the truncation nothing flows into the stack
    for (Index k = static_cast<Index>(lstm_.size()) - 1; k >= 0; --k) {
      Lstm& l = lstm_[k];
      const Index H = l.hidden;
      const nn::LstmParams<float> p = lstm_params(l);
      nn::lstm_backward_step<float>(l.dh.data() + r0 * H, t, p, T, B, H, nullptr,
                                    {l.gates.data(), l.c.data(), l.tanh_c.data(), l.h.data()},
                                    static_cast<float>(config_.recurrent_clip), t == first,
                                    l.scratch.data(), lstm_grads(l));
      float* dinput = nullptr;
      if (k == 0) {
        dinput = dstack_in;
      } else {
        dinput = config_.skip_input ? l.dinput.data() : lstm_[k - 1].dh.data();
      }
      nn::gemm<float>(false, false, B, l.in, 4 * H, 1.0f,
                      nn::lstm_step_dpre(l.scratch.data(), t, B, H), 4 * H, p.w_ih, l.in, 1.0f,
                      dinput + r0 * l.in, l.in);
      if (k > 0 && config_.skip_input) {
        split_rows_add(l.dinput.data() + r0 * l.in, lstm_[k - 1].hidden, stack_in_dims_, B,
                       lstm_[k - 1].dh.data() + r0 * lstm_[k - 1].hidden,
                       dstack_in + r0 * stack_in_dims_);
      }
    }
    dense_backward_data(encoder_, dxin_.data(), r0, B);
  }
  nn::linear_backward<float>(dloss_.data(), dec_out, nullptr, rows, out_layer_.in, out_layer_.out,
                             nullptr, params_.grad(out_layer_.w), params_.grad(out_layer_.b));
  dense_backward_weights(decoder_, stack_out);
  for (std::size_t k = 0; k < lstm_.size(); ++k) {
    Lstm& l = lstm_[k];
    const float* input =
        k == 0 ? stack_in : (config_.skip_input ? l.input.data() : lstm_[k - 1].h.data());
    nn::lstm_backward_weights<float>(input, lstm_params(l), T, first, B, l.in, l.hidden, nullptr,
                                     {l.gates.data(), l.c.data(), l.tanh_c.data(), l.h.data()},
                                     l.scratch.data(), lstm_grads(l), nullptr);
  }
  dense_backward_weights(encoder_, x_);
}

Frames ErdModel::generate(const Frames& prefix, Index n_future, GmmDecode decode, Rng* rng,
                          nn::GmmTemperature temperature, double feedback_noise) {
  Rng* rngs[] = {rng};
  return std::move(generate_batch({&prefix, 1}, n_future, decode,
                                  rng ? std::span<Rng*>(rngs) : std::span<Rng*>(), temperature,
                                  feedback_noise)
                       .front());
}

std::vector<Frames> ErdModel::generate_batch(std::span<const Frames> prefixes, Index n_future,
                                             GmmDecode decode, std::span<Rng*> rngs,
                                             nn::GmmTemperature temperature,
                                             double feedback_noise) {
  const Index D = config_.input_dims;
  const auto B = static_cast<Index>(prefixes.size());
  ERD_CHECK(B >= 1, ErrorKind::kShape, "ERD generate: no prefix");
  const Index T = prefixes[0].rows();
  for (const Frames& p : prefixes) {
    ERD_CHECK(p.cols() == D && p.rows() >= 1 && p.rows() == T, ErrorKind::kShape,
              "ERD generate: prefix is ", p.rows(), "x", p.cols(), ", expected ", T > 0 ? T : 1,
              " frames (the same for every prefix of a batch) of ", D, " dims");
  }
  const bool sample = config_.output == OutputKind::kGmm && decode == GmmDecode::kSample;
  const nn::Bf16Weights bf16(params_.params());  // one copy for every step's forward()
  ERD_CHECK((!sample && feedback_noise == 0.0) || static_cast<Index>(rngs.size()) == B,
            ErrorKind::kInvalidArgument,
            "ERD generate: sampling and feedback noise need one Rng per prefix");
  ERD_CHECK(feedback_noise >= 0.0 && std::isfinite(feedback_noise), ErrorKind::kInvalidArgument,
            "ERD generate: feedback noise ", feedback_noise, ", expected a std >= 0");
  h0_.resize(lstm_.size());
  c0_.resize(lstm_.size());
  std::vector<double> normals(static_cast<std::size_t>(D));
  std::vector<Frames> out(static_cast<std::size_t>(B), Frames(n_future, D));
  // The network's input, [T, B, D]: time-major like training batches.
  std::vector<float> x(static_cast<std::size_t>(T * B * D));
  for (Index t = 0; t < T; ++t) {
    for (Index b = 0; b < B; ++b) {
      const auto row = prefixes[static_cast<std::size_t>(b)].row(t);
      std::copy(row.begin(), row.end(), x.begin() + (t * B + b) * D);
    }
  }
  // Turns the outputs of one step ([B, output_dims()]) into the next frames, x = [B, D].
  auto next_frames = [&](const float* y) {
    for (Index b = 0; b < B; ++b) {
      const float* yb = y + b * output_dims();
      float* frame = x.data() + b * D;
      if (config_.output == OutputKind::kEuclidean) {
        std::copy(yb, yb + D, frame);
      } else if (!sample) {
        nn::gmm_most_probable_mean(yb, D, config_.gmm, frame);
      } else {
        Rng& rng = *rngs[static_cast<std::size_t>(b)];
        for (auto& z : normals) z = rng.normal();
        nn::gmm_sample(yb, D, config_.gmm, rng.uniform(), normals.data(), frame, temperature);
      }
    }
  };
  // Carrying the state gives the same outputs as the reference's re-run from zero state over
  // the whole growing sequence (docs/spec/protocol.md 7.6), at a fraction of the cost.
  auto keep_state = [&](Index last_step) {
    for (std::size_t k = 0; k < lstm_.size(); ++k) {
      const Lstm& l = lstm_[k];
      const Index first = last_step * B * l.hidden, last = (last_step + 1) * B * l.hidden;
      h0_[k].assign(l.h.begin() + first, l.h.begin() + last);
      c0_[k].assign(l.c.begin() + first, l.c.begin() + last);
    }
  };
  use_state_ = false;
  const float* y = forward(x.data(), T, B);
  keep_state(T - 1);
  next_frames(y + (T - 1) * B * output_dims());  // overwrites x's first B rows, now unused
  for (Index f = 0; f < n_future; ++f) {
    for (Index b = 0; b < B; ++b) {
      std::copy(x.begin() + b * D, x.begin() + (b + 1) * D,
                out[static_cast<std::size_t>(b)].row(f).begin());
    }
    if (f + 1 == n_future) break;
    if (feedback_noise > 0.0) {  // the input only: the frame returned stays the prediction
      for (Index b = 0; b < B; ++b) {
        Rng& rng = *rngs[static_cast<std::size_t>(b)];
        for (Index d = 0; d < D; ++d)
          x[static_cast<std::size_t>(b * D + d)] +=
              static_cast<float>(feedback_noise * rng.normal());
      }
    }
    use_state_ = true;
    y = forward(x.data(), 1, B);
    next_frames(y);
    keep_state(0);
  }
  use_state_ = false;
  return out;
}

}  // namespace erd::models
