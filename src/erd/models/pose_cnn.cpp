#include "erd/models/pose_cnn.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"
#include "erd/nn/linear.h"

namespace erd::models {
namespace {

// Zeroes dx where the layer's ReLU output was not positive (in place, after the
// accumulation into it is complete).
void relu_mask(std::vector<float>& d, const std::vector<float>& y) {
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = y[i] > 0.0f ? d[i] : 0.0f;  // a select: vectorises
}

}  // namespace

PoseCnn::PoseCnn(PoseCnnConfig config, std::string prefix, nn::ParamStore& store)
    : config_(config), params_(store) {
  ERD_CHECK(config_.input >= 16 && config_.input % 8 == 0 && config_.joints >= 1 &&
                config_.head_kernel >= 1 && config_.grid() >= 1,
            ErrorKind::kInvalidArgument, "pose cnn: input ", config_.input,
            " must be a multiple of 8 and leave a grid for a ", config_.head_kernel, "x",
            config_.head_kernel, " conv6");
  Index in = 3;
  for (Index l = 0; l < config_.layers(); ++l) {
    const Index out = l < 5 ? config_.channels[static_cast<std::size_t>(l)] : config_.joints;
    const Index k = l == 5 ? config_.head_kernel : (l < 2 ? 5 : 3);
    const std::string name = prefix + "conv" + std::to_string(l + 1);
    w_[static_cast<std::size_t>(l)] = params_.add(name + ".weight", {out, in, k, k});
    b_[static_cast<std::size_t>(l)] = params_.add(name + ".bias", {out});
    in = out;
  }
}

Index PoseCnn::parameters() const {
  Index n = 0;
  for (std::size_t l = 0; l < static_cast<std::size_t>(config_.layers()); ++l)
    n += params_.entry(w_[l]).size + params_.entry(b_[l]).size;
  return n;
}

void PoseCnn::init(Rng& rng) {
  for (std::size_t l = 0; l < static_cast<std::size_t>(config_.layers()); ++l) {
    const auto& shape = params_.entry(w_[l]).shape;
    const double bound = 1.0 / std::sqrt(static_cast<double>(shape[1] * shape[2] * shape[3]));
    params_.init_uniform(w_[l], bound, rng);
    params_.init_uniform(b_[l], bound, rng);
  }
}

nn::Conv2dShape PoseCnn::layer(Index l, Index N) const {
  const Index S = config_.input;
  const auto& c = config_.channels;
  switch (l) {
    case 0:
      return {N, 3, S, S, c[0], 5, 2, 2};
    case 1:
      return {N, c[0], S / 4, S / 4, c[1], 5, 1, 2};
    case 2:
      return {N, c[1], S / 8, S / 8, c[2], 3, 1, 1};
    case 3:
      return {N, c[2], S / 8, S / 8, c[3], 3, 1, 1};
    case 4:
      return {N, c[3], S / 8, S / 8, c[4], 3, 1, 1};
    default:
      return {N, c[4], S / 8, S / 8, config_.joints, config_.head_kernel, 1, 0};
  }
}

void PoseCnn::size_buffers(Index N) {
  if (N == N_) return;
  N_ = N;
  Index col = 0;
  for (Index l = 0; l < config_.layers(); ++l) {
    const nn::Conv2dShape s = layer(l, N);
    col = std::max(col, nn::conv2d_col_size(s));  // one chunk of images at a time
    const auto n = static_cast<std::size_t>(N * s.O * s.Ho() * s.Wo());
    a_[static_cast<std::size_t>(l)].assign(n, 0.0f);
    da_[static_cast<std::size_t>(l)].assign(n, 0.0f);
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const auto n = a_[k].size() / 4;
    p_[k].assign(n, 0.0f);
    dp_[k].assign(n, 0.0f);
    argmax_[k].assign(n, 0);
  }
  col_.assign(static_cast<std::size_t>(col), 0.0f);
}

const float* PoseCnn::forward(const float* images, Index N) {
  ERD_CHECK(N >= 1, ErrorKind::kInvalidArgument, "pose cnn: empty batch");
  size_buffers(N);
  images_ = images;
  for (Index l = 0; l < config_.layers(); ++l) {
    const auto k = static_cast<std::size_t>(l);
    const float* in =
        l == 0 ? images : (l == 1 ? p_[0].data() : (l == 2 ? p_[1].data() : a_[k - 1].data()));
    const nn::Conv2dShape s = layer(l, N);
    nn::conv2d_forward(in, params_.param(w_[k]), params_.param(b_[k]), s, col_.data(),
                       a_[k].data());
    if (l == 5) break;
    nn::relu_forward(a_[k].data(), static_cast<Index>(a_[k].size()), a_[k].data());
    if (l < 2)
      nn::max_pool2_forward(a_[k].data(), N, s.O, s.Ho(), s.Wo(), p_[k].data(), argmax_[k].data());
  }
  return a_[static_cast<std::size_t>(config_.layers() - 1)].data();
}

void PoseCnn::backward(const float* dmaps, const float* dfeatures) {
  ERD_CHECK(N_ >= 1 && images_ != nullptr, ErrorKind::kInvalidArgument,
            "pose cnn: backward before forward");
  const Index N = N_;
  if (config_.maps) {
    std::copy_n(dmaps, da_[5].size(), da_[5].begin());
  } else {
    ERD_CHECK(dfeatures != nullptr, ErrorKind::kInvalidArgument,
              "pose cnn encoder: backward needs dfeatures");
    std::copy_n(dfeatures, da_[4].size(), da_[4].begin());
    relu_mask(da_[4], a_[4]);
  }
  for (Index l = config_.layers() - 1; l >= 0; --l) {
    const auto k = static_cast<std::size_t>(l);
    const nn::Conv2dShape s = layer(l, N);
    const float* in =
        l == 0 ? images_ : (l == 1 ? p_[0].data() : (l == 2 ? p_[1].data() : a_[k - 1].data()));
    // Where this layer's input gradient goes: the pool before it, the layer before, or nowhere.
    std::vector<float>* din =
        l == 0 ? nullptr : (l == 1 ? &dp_[0] : (l == 2 ? &dp_[1] : &da_[k - 1]));
    if (din != nullptr) std::fill(din->begin(), din->end(), 0.0f);
    nn::conv2d_backward(da_[k].data(), in, params_.param(w_[k]), s, col_.data(),
                        din ? din->data() : nullptr, params_.grad(w_[k]), params_.grad(b_[k]));
    if (l == 0) break;
    const auto prev = k - 1;
    if (l == 1 || l == 2) {
      // Through the max pool after layer l - 1.
      const nn::Conv2dShape sp = layer(l - 1, N);
      std::fill(da_[prev].begin(), da_[prev].end(), 0.0f);
      nn::max_pool2_backward(dp_[prev].data(), argmax_[prev].data(), N, sp.O, sp.Ho(), sp.Wo(),
                             da_[prev].data());
    }
    if (l == 5 && dfeatures != nullptr) {
      for (std::size_t i = 0; i < da_[4].size(); ++i) da_[4][i] += dfeatures[i];
    }
    relu_mask(da_[prev], a_[prev]);
  }
}

void add_scales(const float* fine, const float* coarse, Index N, Index K, Index G, float* out) {
  const Index g = G / 2;
  for (Index m = 0; m < N * K; ++m) {
    for (Index i = 0; i < G; ++i) {
      const float* f = fine + (m * G + i) * G;
      const float* c = coarse + (m * g + i / 2) * g;
      float* o = out + (m * G + i) * G;
      for (Index j = 0; j < G; ++j) o[j] = f[j] + c[j / 2];
    }
  }
}

TwoScalePoseCnn::TwoScalePoseCnn(Index joints, Index input, std::array<Index, 5> channels)
    : fine_({input, joints, channels, 5}, "fine.", params_),
      coarse_({input / 2, joints, channels, 3}, "coarse.", params_) {
  params_.finalize();
  ERD_CHECK(2 * coarse_.config().grid() == fine_.config().grid(), ErrorKind::kInvalidArgument,
            "two-scale pose cnn: the coarse grid ", coarse_.config().grid(),
            " is not half the fine grid ", fine_.config().grid());
}

void TwoScalePoseCnn::init(Rng& rng) {
  Rng f = rng.split("fine"), c = rng.split("coarse");
  fine_.init(f);
  coarse_.init(c);
}

const float* TwoScalePoseCnn::forward(const float* fine_images, const float* coarse_images,
                                      Index N) {
  N_ = N;
  const Index K = fine_.config().joints, G = grid();
  const float* f = fine_.forward(fine_images, N);
  const float* c = coarse_.forward(coarse_images, N);
  maps_.resize(static_cast<std::size_t>(N * K * G * G));
  add_scales(f, c, N, K, G, maps_.data());
  return maps_.data();
}

double TwoScalePoseCnn::loss(const float* target) {
  dmaps_.resize(maps_.size());
  double s = 0.0;
  const double inv = 1.0 / static_cast<double>(N_);
  for (std::size_t i = 0; i < maps_.size(); ++i) {
    const double e = static_cast<double>(maps_[i]) - target[i];
    s += e * e;
    dmaps_[i] = static_cast<float>(2.0 * e * inv);
  }
  return s * inv;
}

void TwoScalePoseCnn::backward() {
  const Index K = fine_.config().joints, g = coarse_.config().grid();
  fine_.backward(dmaps_.data());
  dcoarse_.assign(static_cast<std::size_t>(N_ * K * g * g), 0.0f);
  nn::upsample_nearest2x_backward(dmaps_.data(), N_, K, g, g, dcoarse_.data());
  coarse_.backward(dcoarse_.data());
}

}  // namespace erd::models
