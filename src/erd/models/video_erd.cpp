#include "erd/models/video_erd.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/nn/conv.h"
#include "erd/nn/linear.h"
#include "erd/nn/lstm.h"

namespace erd::models {
namespace {

// conv1-5 of the detector's scale, and its conv6 (the maps) with the head.
PoseCnnConfig encoder_config(const VideoErdConfig& c, Index input, Index head_kernel) {
  PoseCnnConfig p{input, c.joints, c.channels, head_kernel};
  p.maps = c.head;
  return p;
}

// The reduction of one scale's CONV5 [N, C, side, side] to R channels, 1 x 1.
nn::Conv2dShape reduce_shape(Index N, Index C, Index side, Index R) {
  return {N, C, side, side, R, 1, 1, 0};
}

}  // namespace

VideoErd::VideoErd(VideoErdConfig config)
    : config_(config),
      fine_(encoder_config(config, config.input, 5), "fine.", params_),
      coarse_(encoder_config(config, config.input / 2, 3), "coarse.", params_) {
  ERD_CHECK(
      config_.input >= 64 && config_.input % 32 == 0 && config_.hidden >= 1 && config_.decoder >= 1,
      ErrorKind::kInvalidArgument, "video erd: the input ", config_.input,
      " must be a multiple of 32 (two poolings of the coarse features), sizes >= 1");
  ERD_CHECK(config_.reduce >= 0, ErrorKind::kInvalidArgument, "video erd: reduce ", config_.reduce,
            ", expected 0 (pooling) or a channel count >= 1");
  const Index H = config_.hidden, D = config_.lstm_input(), G = grid(), C = config_.channels[4];
  if (config_.reduce >
      0) {  // registered only then, so that the pooled network's files stay as they were
    reduce_fine_w_ = params_.add("reduce.fine.weight", {config_.reduce, C, 1, 1});
    reduce_fine_b_ = params_.add("reduce.fine.bias", {config_.reduce});
    reduce_coarse_w_ = params_.add("reduce.coarse.weight", {config_.reduce, C, 1, 1});
    reduce_coarse_b_ = params_.add("reduce.coarse.bias", {config_.reduce});
  }
  w_ih_ = params_.add("lstm.weight_ih_l0", {4 * H, D});
  w_hh_ = params_.add("lstm.weight_hh_l0", {4 * H, H});
  b_ = params_.add("lstm.bias_l0", {4 * H});
  fc1_w_ = params_.add("decoder.0.weight", {config_.decoder, H});
  fc1_b_ = params_.add("decoder.0.bias", {config_.decoder});
  fc2_w_ = params_.add("decoder.2.weight", {config_.joints * G * G, config_.decoder});
  fc2_b_ = params_.add("decoder.2.bias", {config_.joints * G * G});
  params_.finalize();
}

void VideoErd::init(Rng& rng) {
  Rng f = rng.split("fine"), c = rng.split("coarse"), l = rng.split("lstm"),
      d = rng.split("decoder");
  fine_.init(f);
  coarse_.init(c);
  if (config_.reduce >
      0) {  // nn.Conv2d's default, fan-in C; its own stream leaves the others as they were
    Rng r = rng.split("reduce");
    const double a0 = 1.0 / std::sqrt(static_cast<double>(config_.channels[4]));
    for (Index t : {reduce_fine_w_, reduce_fine_b_, reduce_coarse_w_, reduce_coarse_b_})
      params_.init_uniform(t, a0, r);
  }
  const double a = 1.0 / std::sqrt(static_cast<double>(config_.hidden));
  for (Index h : {w_ih_, w_hh_, b_}) params_.init_uniform(h, a, l);
  const double a1 = 1.0 / std::sqrt(static_cast<double>(config_.hidden));
  const double a2 = 1.0 / std::sqrt(static_cast<double>(config_.decoder));
  params_.init_uniform(fc1_w_, a1, d);
  params_.init_uniform(fc1_b_, a1, d);
  params_.init_uniform(fc2_w_, a2, d);
  params_.init_uniform(fc2_b_, a2, d);
  if (config_.head) {
    // The correction starts at zero: the network starts as its per-frame maps.
    for (Index t : {fc2_w_, fc2_b_}) std::fill_n(params_.param(t), params_.entry(t).size, 0.0f);
  }
}

void VideoErd::copy_encoder(const TwoScalePoseCnn& pf) {
  ERD_CHECK(
      pf.fine().config().input == config_.input && pf.fine().config().channels == config_.channels,
      ErrorKind::kInvalidArgument, "video erd: the detector's input ", pf.fine().config().input,
      " or channels differ from the ERD's encoder");
  Index copied = 0;
  for (const auto& e : params_.entries()) {
    if (e.name.rfind("fine.conv", 0) != 0 && e.name.rfind("coarse.conv", 0) != 0)
      continue;  // conv1-6
    const auto src = pf.params().find(e.name);
    ERD_CHECK(src.has_value() && pf.params().entry(*src).shape == e.shape,
              ErrorKind::kInvalidArgument, "video erd: the detector has no tensor ", e.name,
              " of the encoder's shape");
    std::copy_n(pf.params().param(*src), e.size, params_.params().data() + e.offset);
    ++copied;
  }
  const Index expected = config_.head ? 24 : 20;
  ERD_CHECK(copied == expected, ErrorKind::kInternal, "video erd: copied ", copied,
            " encoder tensors, not ", expected);
}

void VideoErd::copy_weights(const VideoErd& other) {
  ERD_CHECK(other.config_ == config_, ErrorKind::kInvalidArgument,
            "video erd: copying the weights of a network of another configuration (hidden ",
            other.config_.hidden, ", decoder ", other.config_.decoder, ", reduce ",
            other.config_.reduce, "; expected ", config_.hidden, ", ", config_.decoder, ", ",
            config_.reduce, ", and the same input, channels, head and context)");
  std::copy(other.params_.params().begin(), other.params_.params().end(), params_.params().begin());
}

bool VideoErd::in_encoder(std::string_view name) {
  for (std::string_view scale : {"fine.conv", "coarse.conv"})
    if (name.starts_with(scale) && name.size() > scale.size() && name[scale.size()] >= '1' &&
        name[scale.size()] <= '5')
      return true;
  return false;
}

std::vector<std::pair<Index, Index>> VideoErd::encoder_ranges() const {
  std::vector<std::pair<Index, Index>> out;
  for (const auto& e : params_.entries()) {
    if (!in_encoder(e.name)) continue;
    if (!out.empty() && out.back().first + out.back().second == e.offset) {
      out.back().second += e.size;
    } else {
      out.emplace_back(e.offset, e.size);
    }
  }
  return out;
}

std::pair<Index, Index> VideoErd::lstm_steps() const {
  return config_.no_context ? std::pair<Index, Index>{1, T_ * B_} : std::pair<Index, Index>{T_, B_};
}

const float* VideoErd::forward(const float* fine_images, const float* coarse_images, Index steps,
                               Index B) {
  ERD_CHECK(steps >= 1 && B >= 1, ErrorKind::kInvalidArgument, "video erd: empty clip batch");
  T_ = steps;
  B_ = B;
  const Index N = steps * B, C = config_.channels[4], S = config_.input / 8, s = S / 2;
  const Index H = config_.hidden, D = config_.lstm_input(), G = grid(), K = config_.joints;
  const auto n = [](Index v) { return static_cast<std::size_t>(v); };
  // Each scale's maps with the head (else its features), and its CONV5 features [N, C, S, S].
  const float* fine_maps = fine_.forward(fine_images, N);
  const float* coarse_maps = coarse_.forward(coarse_images, N);
  const float* f5 = fine_.features();
  const float* c5 = coarse_.features();
  const Index R = config_.reduce;
  if (R > 0) {
    feat_fine_.resize(n(N * R * S * S));
    feat_coarse_.resize(n(N * R * s * s));
    nn::conv2d_forward<float>(f5, params_.param(reduce_fine_w_), params_.param(reduce_fine_b_),
                              reduce_shape(N, C, S, R), nullptr, feat_fine_.data());
    nn::conv2d_forward<float>(c5, params_.param(reduce_coarse_w_), params_.param(reduce_coarse_b_),
                              reduce_shape(N, C, s, R), nullptr, feat_coarse_.data());
  } else {
    feat_fine_.resize(n(N * C * (S / 2) * (S / 2)));
    feat_coarse_.resize(n(N * C * (s / 2) * (s / 2)));
    argmax_fine_.resize(feat_fine_.size());
    argmax_coarse_.resize(feat_coarse_.size());
    nn::max_pool2_forward(f5, N, C, S, S, feat_fine_.data(), argmax_fine_.data());
    nn::max_pool2_forward(c5, N, C, s, s, feat_coarse_.data(), argmax_coarse_.data());
  }
  const Index pf = static_cast<Index>(feat_fine_.size()) / N,
              pc = static_cast<Index>(feat_coarse_.size()) / N;
  x_.resize(n(N * D));
  for (Index i = 0; i < N; ++i) {
    std::copy_n(feat_fine_.begin() + i * pf, pf, x_.begin() + i * D);
    std::copy_n(feat_coarse_.begin() + i * pc, pc, x_.begin() + i * D + pf);
  }
  gates_.resize(n(N * 4 * H));
  c_.resize(n(N * H));
  tanh_c_.resize(c_.size());
  h_.resize(c_.size());
  const auto [lt, lb] = lstm_steps();
  nn::lstm_forward<float>(
      x_.data(), {params_.param(w_ih_), params_.param(w_hh_), params_.param(b_), nullptr}, lt, lb,
      D, H, nullptr, nullptr, {gates_.data(), c_.data(), tanh_c_.data(), h_.data()});
  z_.resize(n(N * config_.decoder));
  nn::linear_forward(h_.data(), params_.param(fc1_w_), params_.param(fc1_b_), N, H, config_.decoder,
                     z_.data());
  nn::relu_forward(z_.data(), static_cast<Index>(z_.size()), z_.data());
  maps_.resize(n(N * K * G * G));
  nn::linear_forward(z_.data(), params_.param(fc2_w_), params_.param(fc2_b_), N, config_.decoder,
                     K * G * G, maps_.data());
  if (config_.head) {
    // The per-frame maps of the two scales (exactly TwoScalePoseCnn's), then the correction.
    head_maps_.resize(maps_.size());
    add_scales(fine_maps, coarse_maps, N, K, G, head_maps_.data());
    for (std::size_t i = 0; i < maps_.size(); ++i) maps_[i] = head_maps_[i] + maps_[i];
  }
  return maps_.data();
}

double VideoErd::loss(const float* target) {
  dmaps_.resize(maps_.size());
  double s = 0.0;
  const double inv = 1.0 / static_cast<double>(T_ * B_);
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    const double e = static_cast<double>(maps_[i]) - target[i];
    s += e * e;
    dmaps_[i] = static_cast<float>(2.0 * e * inv);
  }
  return s * inv;
}

void VideoErd::backward() {
  ERD_CHECK(T_ >= 1 && dmaps_.size() == maps_.size(), ErrorKind::kInvalidArgument,
            "video erd: backward before forward and loss");
  const Index N = T_ * B_, C = config_.channels[4], S = config_.input / 8, s = S / 2;
  const Index H = config_.hidden, D = config_.lstm_input(), G = grid(), K = config_.joints;
  const Index F = config_.decoder;
  const auto n = [](Index v) { return static_cast<std::size_t>(v); };
  dz_.assign(n(N * F), 0.0f);
  nn::linear_backward(dmaps_.data(), z_.data(), params_.param(fc2_w_), N, F, K * G * G, dz_.data(),
                      params_.grad(fc2_w_), params_.grad(fc2_b_));
  for (std::size_t i = 0; i < dz_.size(); ++i)
    if (!(z_[i] > 0.0f)) dz_[i] = 0.0f;
  dh_.assign(n(N * H), 0.0f);
  nn::linear_backward(dz_.data(), h_.data(), params_.param(fc1_w_), N, H, F, dh_.data(),
                      params_.grad(fc1_w_), params_.grad(fc1_b_));
  dx_.assign(n(N * D), 0.0f);
  const auto [lt, lb] = lstm_steps();
  scratch_.resize(n(nn::lstm_scratch_size(lt, lb, H)));
  nn::lstm_backward<float>(
      dh_.data(), x_.data(),
      {params_.param(w_ih_), params_.param(w_hh_), params_.param(b_), nullptr}, lt, lb, D, H,
      nullptr, nullptr, {gates_.data(), c_.data(), tanh_c_.data(), h_.data()}, 0.0f, 0,
      scratch_.data(), {params_.grad(w_ih_), params_.grad(w_hh_), params_.grad(b_), nullptr},
      dx_.data());
  const Index pf = static_cast<Index>(feat_fine_.size()) / N,
              pc = static_cast<Index>(feat_coarse_.size()) / N;
  dfeat_fine_.resize(feat_fine_.size());
  dfeat_coarse_.resize(feat_coarse_.size());
  for (Index i = 0; i < N; ++i) {
    std::copy_n(dx_.begin() + i * D, pf, dfeat_fine_.begin() + i * pf);
    std::copy_n(dx_.begin() + i * D + pf, pc, dfeat_coarse_.begin() + i * pc);
  }
  dfine_.assign(n(N * C * S * S), 0.0f);
  dcoarse_.assign(n(N * C * s * s), 0.0f);
  if (const Index R = config_.reduce; R > 0) {
    nn::conv2d_backward<float>(dfeat_fine_.data(), fine_.features(), params_.param(reduce_fine_w_),
                               reduce_shape(N, C, S, R), nullptr, dfine_.data(),
                               params_.grad(reduce_fine_w_), params_.grad(reduce_fine_b_));
    nn::conv2d_backward<float>(dfeat_coarse_.data(), coarse_.features(),
                               params_.param(reduce_coarse_w_), reduce_shape(N, C, s, R), nullptr,
                               dcoarse_.data(), params_.grad(reduce_coarse_w_),
                               params_.grad(reduce_coarse_b_));
  } else {
    nn::max_pool2_backward(dfeat_fine_.data(), argmax_fine_.data(), N, C, S, S, dfine_.data());
    nn::max_pool2_backward(dfeat_coarse_.data(), argmax_coarse_.data(), N, C, s, s,
                           dcoarse_.data());
  }
  if (config_.head) {
    // The maps' gradient reaches each scale's conv6 as the two-scale sum routes it.
    dhead_coarse_.assign(n(N * K * (G / 2) * (G / 2)), 0.0f);
    nn::upsample_nearest2x_backward(dmaps_.data(), N, K, G / 2, G / 2, dhead_coarse_.data());
    fine_.backward(dmaps_.data(), dfine_.data());
    coarse_.backward(dhead_coarse_.data(), dcoarse_.data());
  } else {
    fine_.backward(nullptr, dfine_.data());
    coarse_.backward(nullptr, dcoarse_.data());
  }
}

}  // namespace erd::models
