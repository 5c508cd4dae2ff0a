// File: models/pose_cnn.h
//
// The per-frame body-part detector of the video tasks (PF; ERD paper section 3.2,
// docs/spec/video.md 1.2 and 4.6): five convolutional layers in the manner of Krizhevsky et al. and
// a sixth whose output channels are the K joint heat maps, on one image scale:
//
//   conv1 5x5/2 -> ReLU -> max pool 2 -> conv2 5x5 -> ReLU -> max pool 2 -> conv3 3x3 -> ReLU
//   -> conv4 3x3 -> ReLU -> conv5 3x3 -> ReLU (the CONV5 features the video ERD reads)
//   -> conv6 'valid' (K maps, linear)
//
// Total stride 8, 'same' padding up to conv5, so a 128 x 128 crop gives 16 x 16 features and
// with a 5 x 5 conv6 the 12 x 12 fine maps; a 64 x 64 crop with a 3 x 3 conv6 gives 6 x 6. The
// two-scale detector (TwoScalePoseCnn) upsamples the coarse maps to 12 x 12 and adds them to
// the fine ones, trained jointly with one Euclidean loss on the sum, as the paper does.
//
// Images are NCHW floats (the crop's RGB scaled to [-0.5, 0.5]); maps [N, K, G, G]. Buffers
// are sized on the first call with a batch and reused; backward accumulates parameter
// gradients (+=), like every op of nn/.
//
//   TwoScalePoseCnn pf;                                   // 128 and 64 -> 12 x 12
//   Rng rng(1); pf.init(rng);
//   const float* maps = pf.forward(fine_images, coarse_images, N);
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "erd/core/rng.h"
#include "erd/nn/conv.h"
#include "erd/nn/param_store.h"

namespace erd::models {

struct PoseCnnConfig {
  Index input = 128;  // crop side, a multiple of 8
  Index joints = 14;
  std::array<Index, 5> channels = {32, 64, 96, 96, 64};
  Index head_kernel = 5;  // conv6: 5 on 16 x 16 -> 12 x 12; 3 on 8 x 8 -> 6 x 6
  bool maps = true;       // false: conv1-5 only, the encoder of the video ERD (no conv6)
  Index layers() const { return maps ? 6 : 5; }
  Index features_side() const { return input / 8; }
  Index grid() const { return features_side() - head_kernel + 1; }
};

class PoseCnn {
 public:
  // Registers the parameters in `store` (the owner finalizes it before the first use), named
  // with `prefix` ("fine." -> "fine.conv1.weight", PyTorch's nn.Conv2d layout).
  PoseCnn(PoseCnnConfig config, std::string prefix, nn::ParamStore& store);
  const PoseCnnConfig& config() const { return config_; }
  nn::ParamStore& params() { return params_; }
  const nn::ParamStore& params() const { return params_; }
  // PyTorch's nn.Conv2d default: weights and biases U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
  void init(Rng& rng);
  Index parameters() const;  // of this scale

  // images [N, 3, S, S] -> maps [N, K, G, G] (without conv6: the features), valid until the
  // next call.
  const float* forward(const float* images, Index N);
  // conv5's output [N, C5, S/8, S/8] of the last forward (after its ReLU).
  const float* features() const { return a_[4].data(); }
  // dmaps [N, K, G, G] (and optionally dfeatures, the gradient of a consumer of features())
  // -> parameter gradients (+=). Without conv6, dmaps is ignored and dfeatures required.
  void backward(const float* dmaps, const float* dfeatures = nullptr);

  Index batch() const { return N_; }

 private:
  void size_buffers(Index N);
  nn::Conv2dShape layer(Index l, Index N) const;

  PoseCnnConfig config_;
  nn::ParamStore& params_;
  std::array<Index, 6> w_{}, b_{};
  Index N_ = 0;
  const float* images_ = nullptr;
  // a_[l]: layer l's output after ReLU (l < 5) or the maps (l = 5); p_[0], p_[1] the pools.
  std::array<std::vector<float>, 6> a_, da_;
  std::array<std::vector<float>, 2> p_, dp_;
  std::array<std::vector<std::int32_t>, 2> argmax_;
  std::vector<float> col_;
};

// The two scales' sum (the paper's): out [N, K, G, G] = fine [N, K, G, G] + the coarse maps
// [N, K, G/2, G/2] upsampled (nearest), G even. Its gradient: the fine maps get dout, the
// coarse the 2 x 2 block sums of dout (nn::upsample_nearest2x_backward).
void add_scales(const float* fine, const float* coarse, Index N, Index K, Index G, float* out);

// Fine (128 -> 12 x 12) and coarse (64 -> 6 x 6, upsampled) detectors summed, their
// parameters in one store ("fine.*", "coarse.*") for the optimiser, clipping and files.
class TwoScalePoseCnn {
 public:
  explicit TwoScalePoseCnn(Index joints = 14, Index input = 128,
                           std::array<Index, 5> channels = {32, 64, 96, 96, 64});
  nn::ParamStore& params() { return params_; }
  const nn::ParamStore& params() const { return params_; }
  PoseCnn& fine() { return fine_; }
  PoseCnn& coarse() { return coarse_; }
  const PoseCnn& fine() const { return fine_; }
  const PoseCnn& coarse() const { return coarse_; }
  void init(Rng& rng);
  // fine_images [N, 3, S, S], coarse_images [N, 3, S/2, S/2] -> maps [N, K, G, G].
  const float* forward(const float* fine_images, const float* coarse_images, Index N);
  // The Euclidean loss of the paper: sum of squared differences over all maps, / N.
  double loss(const float* target);
  void backward();  // of loss()
  Index grid() const { return fine_.config().grid(); }

 private:
  nn::ParamStore params_;  // before fine_ and coarse_, which register in it
  PoseCnn fine_, coarse_;
  Index N_ = 0;
  std::vector<float> maps_, dmaps_, dcoarse_;
};

}  // namespace erd::models
