// File: models/video_erd.h
//
// The ERD of the video tasks (paper section 3.2, docs/spec/video.md 1.3 and 4.6): the labeller
// (maps of the frame seen) and the forecaster (maps 400 ms ahead) share this network and differ
// only in their targets.
//
//   encoder  conv1-5 of the two-scale detector (PoseCnn without conv6), initialised from the
//            trained PF or at random (the paper's Figure 3 compares the two)
//   x_t      CONV5 features, not heat maps: fine 16x16xC and coarse 8x8xC, each max-pooled
//            2 x 2, flattened and concatenated (D = 80 C = 5120 for C = 64); or, with
//            `reduce` R > 0, each taken through a learned 1x1 convolution to R channels at
//            its full resolution instead of pooled (D = 320 R): the spatial detail the pooling
//            drops reaches the LSTM, and R bounds the input weights' size. The reduction is
//            linear (no ReLU): it is a factorisation of the LSTM's input projection, per
//            position of rank R, that cuts no CONV5 response at the start
//   LSTM     one layer of `hidden` units over the clip, state reset per clip; with
//            `no_context`, reset at every frame (the control without temporal context:
//            the same network and recipe, so what the ERD gains over it is due to time)
//   decoder  FC(decoder) -> ReLU -> FC(K * 12 * 12), the 12 x 12 heat maps (linear)
//   head     (optional, ours, not the paper's) the encoders keep the detector's conv6 (each
//            PoseCnn with its maps), summed over the scales as TwoScalePoseCnn does
//            (add_scales) and added to the decoder's maps: the LSTM
//            then learns a correction of the per-frame maps (for the forecaster, of "no
//            motion") instead of the maps from scratch, and with the last decoder layer
//            started at zero the network starts as the PF it was copied from
//
// Why one recurrent core reads both scales instead of one ERD per scale as the PF has: the
// LSTM's input weights dominate the size (4 * hidden * D), and two of them would double a
// model file we ship; the pooling before the LSTM is the CPU and size saving docs/spec/video.md 4.6
// suggests (without it D = 20480). The whole network is trained jointly end to end on the
// Euclidean heat-map loss, as the paper stresses.
//
// Clips are time-major: image n = t * B + b, maps [T * B, K, G, G], like nn/lstm.h.
//
//   VideoErd erd({});                       // 14 joints, 128 / 64 crops, 256 LSTM units
//   erd.init(rng); erd.copy_encoder(pf);    // the paper's initialisation
//   forecaster.copy_weights(labeller);      // a forecaster that starts as a trained labeller
//   const float* maps = erd.forward(fine, coarse, T, B);
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "erd/core/rng.h"
#include "erd/models/pose_cnn.h"
#include "erd/nn/param_store.h"

namespace erd::models {

struct VideoErdConfig {
  Index joints = 14;
  Index input = 128;  // fine crop side; the coarse crop is half
  std::array<Index, 5> channels = {32, 64, 96, 96, 64};
  Index hidden = 256;       // LSTM units
  Index decoder = 512;      // the first decoder layer
  bool head = false;        // the per-frame maps added to the decoder's (see above)
  Index reduce = 0;         // 0: CONV5 max-pooled 2 x 2; R > 0: a 1x1 conv to R channels, unpooled
  bool no_context = false;  // the LSTM state reset at every frame instead of per clip
  Index grid() const { return input / 8 - 4; }  // 12 for 128 (the PF's fine grid)
  // D: the two scales' features per frame (CONV5 sides input / 8 and input / 16).
  Index lstm_input() const {
    const Index f = input / 8, c = input / 16;
    return reduce > 0 ? reduce * (f * f + c * c)
                      : channels[4] * ((f / 2) * (f / 2) + (c / 2) * (c / 2));
  }
  bool operator==(const VideoErdConfig&) const = default;
};

class VideoErd {
 public:
  explicit VideoErd(VideoErdConfig config);
  const VideoErdConfig& config() const { return config_; }
  nn::ParamStore& params() { return params_; }
  const nn::ParamStore& params() const { return params_; }
  Index grid() const { return config_.grid(); }

  // Conv layers as PyTorch's default (PoseCnn::init), LSTM and decoder U(-1/sqrt(fan_in), ..)
  // (PyTorch's nn.LSTM and nn.Linear defaults).
  void init(Rng& rng);
  // With the head, the last decoder layer zero.
  // Copies conv1-5 of both scales (with the head also conv6) from a trained detector (same
  // input and channels).
  void copy_encoder(const TwoScalePoseCnn& pf);
  // Copies every parameter of another video ERD of the same configuration (a forecaster
  // started from a trained labeller: the two differ only in their targets).
  void copy_weights(const VideoErd& other);
  // Whether a parameter belongs to the encoder, conv1-5 of either scale: the layers copied
  // from the PF that --freeze-encoder and --encoder-lr-scale address. The head's conv6, the
  // reduction, the LSTM and the decoder are the "new layers".
  static bool in_encoder(std::string_view name);
  // The encoder's tensors as [offset, offset + size) ranges of params(), adjacent ones merged.
  std::vector<std::pair<Index, Index>> encoder_ranges() const;

  // fine [T*B, 3, S, S], coarse [T*B, 3, S/2, S/2] -> maps [T*B, K, G, G], valid until the
  // next call.
  const float* forward(const float* fine_images, const float* coarse_images, Index steps, Index B);
  // Sum of squared differences over all maps, / (T * B) (per frame, like the PF's loss).
  double loss(const float* target);
  void backward();  // of loss(); parameter gradients (+=)

 private:
  // The LSTM's time steps and batch for a clip batch: T x B, or 1 x T*B without context.
  std::pair<Index, Index> lstm_steps() const;

  VideoErdConfig config_;
  nn::ParamStore params_;  // before the encoders, which register in it
  PoseCnn fine_, coarse_;
  Index reduce_fine_w_ = -1, reduce_fine_b_ = -1, reduce_coarse_w_ = -1, reduce_coarse_b_ = -1;
  Index w_ih_, w_hh_, b_, fc1_w_, fc1_b_, fc2_w_, fc2_b_;
  Index T_ = 0, B_ = 0;
  std::vector<float> head_maps_, dhead_coarse_;  // with the head: the per-frame maps
  // Each scale's part of x_t: CONV5 pooled, or reduced by the 1x1 convolution.
  std::vector<float> feat_fine_, feat_coarse_, x_;
  std::vector<std::int32_t> argmax_fine_, argmax_coarse_;
  std::vector<float> gates_, c_, tanh_c_, h_, z_, maps_;
  std::vector<float> dmaps_, dz_, dh_, dx_, dfeat_fine_, dfeat_coarse_, dfine_, dcoarse_, scratch_;
};

}  // namespace erd::models
