// File: models/erd.h
//
// The Encoder-Recurrent-Decoder of Fragkiadaki et al. (ICCV 2015, section 3.1) and, as a
// configuration of the same network, its LSTM-3LR baseline (section 4):
//
//   x_t -> encoder MLP -> LSTM stack -> decoder MLP -> output layer -> prediction of x_{t+1}
//
// Every size, the number of layers, the skip connections of the SRNN re-implementation
// (skip input: LSTM layer k > 0 also sees the stack input; skip output: the decoder sees
// all LSTM layers' outputs), peepholes and the output type (Euclidean regression or the
// paper's Gaussian mixture) are configuration. Presets give the published networks
// (docs/spec/protocol.md 7.1-7.3): erd_paper_config() has 17,348,054 parameters at D = 54 and
// lstm3lr_paper_config() 20,831,054.
//
// Sequences are time-major [T, B, D] in normalised units. The model sees tensors only;
// data sets, files and normalisation belong to its callers.
//
//   ErdModel model(erd_paper_config(54));
//   Rng rng(1); model.init(rng);
//   model.forward(x, T, B);  double loss = model.loss(targets);  model.backward();
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "erd/core/frames.h"
#include "erd/core/rng.h"
#include "erd/nn/loss.h"
#include "erd/nn/param_store.h"

namespace erd::models {

struct DenseSpec {
  Index size;
  bool relu;
};

enum class OutputKind { kEuclidean, kGmm };

struct ErdConfig {
  std::string name = "erd";
  Index input_dims = 54;  // D: the used dims of the normalised frame (docs/spec/protocol.md 1.5)
  std::vector<DenseSpec> encoder = {{500, true}, {500, false}};
  std::vector<Index> lstm = {1000, 1000};
  bool skip_input = true;
  bool skip_output = true;
  bool peepholes = true;
  std::vector<DenseSpec> decoder = {{500, true}, {100, true}};
  OutputKind output = OutputKind::kEuclidean;
  nn::GmmConfig gmm;
  double init_scale = 0.05;      // weights from U(-a, a), biases 0 (docs/spec/protocol.md 7.3)
  double recurrent_clip = 25.0;  // elementwise clip of the gradient carried through h and c
  // BPTT through the last this many steps of a window (the reference's truncate_gradient,
  // docs/spec/protocol.md 7.5); 0: the whole window.
  Index bptt_truncate = 100;
};

ErdConfig erd_paper_config(Index input_dims);
ErdConfig lstm3lr_paper_config(Index input_dims);

// How a GMM model turns its output into the next frame when generating.
enum class GmmDecode { kMostProbableMean, kSample };

class ErdModel {
 public:
  // max_parameters >= 0 refuses (kParse) a configuration with more parameters than that
  // before anything is allocated: a model file's configuration must fit the tensors it has.
  explicit ErdModel(ErdConfig config, Index max_parameters = -1);

  const ErdConfig& config() const { return config_; }
  nn::ParamStore& params() { return params_; }
  const nn::ParamStore& params() const { return params_; }
  Index output_dims() const;  // D, or K(1 + 2D) for the GMM

  void init(Rng& rng);

  // x: [T, B, D] -> the network output [T, B, output_dims()], valid until the next call.
  const float* forward(const float* x, Index steps, Index batch);
  // Auto-conditioning (Zhou, Li et al., ICLR 2018; docs/spec/long_synthesis.md): the same, but
  // where feedback[t] is nonzero the input of step t is the network's own output at step
  // t - 1 instead of x's row t (feedback[0] must be 0), and backward() carries the gradient
  // back through that output into the steps before, as the acLSTM's autograd does. Steps
  // then run one after another through every layer (B-row products instead of T*B-row
  // ones). Euclidean output only: a GMM's output is not a frame. inputs() gives what each
  // step was fed.
  const float* forward_fed_back(const float* x, std::span<const char> feedback, Index steps,
                                Index batch);
  // The inputs of the last forward, [T, B, D]: x, or for forward_fed_back x with the fed-back
  // rows replaced.
  const float* inputs() const { return x_; }
  // After forward: the loss against next-frame targets [T, B, D], and its gradient kept
  // for backward.
  double loss(const float* targets);
  // Accumulates the parameter gradients of the last forward/loss into params().grads().
  void backward();

  // Observes `prefix` ([n, D], normalised) and feeds each prediction back as the next
  // input for n_future frames; returns them [n_future, D]. `rng` is needed for kSample, which
  // draws at `temperature` (nn::gmm_sample), and for feedback_noise > 0: Gaussian noise of
  // that std (in the normalised units, like the training's noise curriculum) added to each
  // frame fed back, not to the frame returned (docs/spec/long_synthesis.md 5).
  Frames generate(const Frames& prefix, Index n_future,
                  GmmDecode decode = GmmDecode::kMostProbableMean, Rng* rng = nullptr,
                  nn::GmmTemperature temperature = {}, double feedback_noise = 0.0);
  // The same for B prefixes of one length at once: each layer and step is one GEMM of B rows
  // instead of B matrix-vector products that each read all the weights (3-5x faster per
  // prefix on a 1000-unit LSTM). A prediction equals generate()'s up to float rounding
  // (the products sum in another order). kSample and feedback noise need rngs, one per prefix.
  std::vector<Frames> generate_batch(std::span<const Frames> prefixes, Index n_future,
                                     GmmDecode decode = GmmDecode::kMostProbableMean,
                                     std::span<Rng*> rngs = {}, nn::GmmTemperature temperature = {},
                                     double feedback_noise = 0.0);

 private:
  struct Dense {
    Index in, out;
    bool relu;
    Index w, b;         // ParamStore handles
    FloatBuffer y, dy;  // [T*B, out]
  };
  struct Lstm {
    Index in, hidden;
    Index w_ih, w_hh, b, peep;  // peep = -1 without peepholes
    FloatBuffer input, dinput;  // [T*B, in], only when the input is a concatenation
    FloatBuffer gates, c, tanh_c, h, dh, scratch;
  };

  void allocate(Index steps, Index batch);
  // Every layer for steps [t0, t0 + nt), on inputs x_ (earlier steps already run).
  void forward_steps(Index t0, Index nt);
  // Fills (for k > 0 with skip input) and returns layer k's input, the whole [T*B, in]
  // buffer; rows [r0, r0 + nr) are valid.
  const float* lstm_input(std::size_t k, const float* stack_in, Index r0, Index nr);
  // Dense layers on rows [r0, r0 + nr) of x ([T*B, in]) into their y.
  void run_dense_forward(std::vector<Dense>& layers, const float* x, Index in, Index r0, Index nr);
  // The data part of backward through dense layers on rows [r0, r0 + nr) whose last dy is
  // filled there: applies the ReLU masks to dy and adds the input gradient to dx_out
  // ([T*B, in], may be nullptr).
  void dense_backward_data(std::vector<Dense>& layers, float* dx_out, Index r0, Index nr);
  // The weight gradients of dense layers over all rows, from the masked dy.
  void dense_backward_weights(std::vector<Dense>& layers, const float* x);
  void backward_fed_back();

  ErdConfig config_;
  nn::ParamStore params_;
  std::vector<Dense> encoder_, decoder_;
  Dense out_layer_;
  std::vector<Lstm> lstm_;
  Index stack_in_dims_ = 0, stack_out_dims_ = 0;
  Index steps_ = 0, batch_ = 0, capacity_ = 0;
  const float* x_ = nullptr;    // input of the last forward (caller-owned, or xin_)
  std::vector<char> feedback_;  // of the last forward; empty: every input from x
  FloatBuffer xin_, dxin_;      // forward_fed_back's inputs [T*B, D] and their gradient
  FloatBuffer stack_out_, dstack_out_, dloss_;
  // Initial state of the next forward, per layer ([B, H] each), for generation.
  std::vector<FloatBuffer> h0_, c0_;
  bool use_state_ = false;
};

}  // namespace erd::models
