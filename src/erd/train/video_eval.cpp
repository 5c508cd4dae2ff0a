#include "erd/train/video_eval.h"

#include <algorithm>

#include "erd/baselines/optical_flow.h"
#include "erd/baselines/viterbi.h"
#include "erd/core/error.h"
#include "erd/core/parallel.h"

namespace erd::train {

VideoEvaluation::VideoEvaluation(const data::H36mDataset& dataset, const VideoEvalOptions& options,
                                 ProgressSink& progress)
    : o_(options),
      test_(dataset, {options.subject}, options.actions, options.seed, progress, options.render) {
  const bool forecast = o_.forecast;
  if (!o_.pf.empty()) pf_ = load_pose_model(o_.pf);
  ERD_CHECK(o_.erd_names.empty() || o_.erd_names.size() == o_.erds.size(),
            ErrorKind::kInvalidArgument, "--erd-names: ", o_.erd_names.size(), " names for ",
            o_.erds.size(), " --erd files");
  for (std::size_t e = 0; e < o_.erds.size(); ++e) {
    Erd run;
    run.path = o_.erds[e];
    run.name = !o_.erd_names.empty() ? o_.erd_names[e]
               : e == 0              ? "ERD"
                                     : "ERD-" + std::to_string(e + 1);
    run.file = load_video_erd(run.path);
    ERD_CHECK(run.file.ahead == (forecast ? kVideoForecastAhead : 0), ErrorKind::kInvalidArgument,
              run.path, " predicts ", run.file.ahead, " frames ahead; --task ",
              forecast ? "forecast" : "label", " needs a ",
              forecast ? "forecaster (10)" : "labeller (0)");
    erds_.push_back(std::move(run));
  }
  const models::VideoErd* first_erd = erds_.empty() ? nullptr : erds_.front().file.model.get();
  side_ = pf_ ? pf_->model->fine().config().input : first_erd ? first_erd->config().input : 128;
  grid_ = pf_ ? pf_->model->grid() : first_erd ? first_erd->grid() : 12;
  for (const Erd& r : erds_)
    ERD_CHECK(r.file.model->config().input == side_ && r.file.model->grid() == grid_,
              ErrorKind::kInvalidArgument, r.path, " reads ", r.file.model->config().input,
              " px crops, not ", side_, " px as the others");
  const Index ahead = forecast ? kVideoForecastAhead : 0;
  for (Index s = 0; s < test_.sequences(); ++s)
    for (int c = 1; c <= 4; ++c)
      for (Index t = forecast ? 1 : 0; t + o_.clip + ahead <= test_.frames(s); t += o_.clip_every)
        clips_.push_back({s, t, c});
  ERD_CHECK(!clips_.empty(), ErrorKind::kInvalidArgument,
            "video-eval: no sequence holds a clip of ", o_.clip, " frames");

  const auto add = [&](const std::string& name) {
    methods_.push_back(name);
    return static_cast<Index>(methods_.size()) - 1;
  };
  const auto add_erds = [&] {
    for (const Erd& r : erds_) erd_methods_.push_back(add(r.name));
  };
  if (forecast) {
    add_erds();
    if (pf_) {
      pf_method_ = add("NM");
      of_ = add("OF");
      of_continuous_ = add("OF-continuous");
      of_exact_ = add("OF-exact-flow");
      baseline_methods_ = {pf_method_, of_};
    }
    nm_exact_ = add("NM-exact");
    cv_exact_ = add("CV-exact");
  } else {
    if (pf_) {
      pf_method_ = add("PF");
      viterbi_method_ = add("VITERBI");
      baseline_methods_ = {pf_method_, viterbi_method_};
    }
    add_erds();
  }
  oracle_ = add("Oracle");
}

void VideoEvaluation::run(VideoFrameSink& sink, ProgressSink& progress) {
  const bool forecast = o_.forecast;
  constexpr Index kAhead = kVideoForecastAhead;
  const Index S = side_, G = grid_, K = video::kVideoJointCount, L = o_.clip, GG = G * G;
  const bool images = pf_ || !erds_.empty();
  std::vector<float> fine(images ? static_cast<std::size_t>(L * 3 * S * S) : 0),
      coarse(fine.size() / 4);
  std::vector<float> pf_maps(static_cast<std::size_t>(L * K * GG));
  for (Erd& r : erds_) r.maps.resize(pf_maps.size());
  std::vector<float> joint_maps(static_cast<std::size_t>(L * GG));
  std::vector<VideoSample> samples(static_cast<std::size_t>(L));
  std::vector<std::vector<Index>> paths(static_cast<std::size_t>(K));
  std::vector<Eigen::Vector2d> of_at(static_cast<std::size_t>(L * K)), of_exact_at(of_at.size());
  VideoScoredFrame frame;
  frame.predicted.assign(methods_.size(),
                         std::vector<Eigen::Vector2d>(static_cast<std::size_t>(K)));
  frame.crop_side = S;
  const auto at = [&](Index method) -> std::vector<Eigen::Vector2d>& {
    return frame.predicted[static_cast<std::size_t>(method)];
  };
  progress.begin("scoring clips", clips());
  for (std::size_t i = 0; i < clips_.size(); ++i) {
    const Clip& clip = clips_[i];
    // Each clip is one unit of the paired bootstrap.
    sink.next_clip();
    core::parallel_for(L, [&](Index b) {
      samples[static_cast<std::size_t>(b)] =
          test_.render(clip.sequence, clip.camera, clip.start + b, {S, 0.0, G},
                       images ? fine.data() + b * 3 * S * S : nullptr,
                       images ? coarse.data() + b * 3 * (S / 2) * (S / 2) : nullptr, nullptr);
    });
    if (pf_) {
      for (Index first = 0; first < L; first += o_.batch) {
        const Index n = std::min<Index>(o_.batch, L - first);
        const float* maps = pf_->model->forward(fine.data() + first * 3 * S * S,
                                                coarse.data() + first * 3 * (S / 2) * (S / 2), n);
        std::copy_n(maps, n * K * GG, pf_maps.begin() + first * K * GG);
      }
    }
    // The ERD reads the clip causally from its first frame (state reset per clip, B = 1).
    for (Erd& r : erds_)
      std::copy_n(r.file.model->forward(fine.data(), coarse.data(), L, 1), L * K * GG,
                  r.maps.begin());
    if (pf_ && forecast) {
      // OF (docs/spec/video.md 7.2): the flow at the PF's detection between frame t and frame
      // t - 1 rendered in t's window, extrapolated 10 frames; and the same with the exact
      // motion of the joint (the oracle-flow check, which separates flow errors from the
      // constant-velocity model's).
      core::parallel_for(L, [&](Index t) {
        const VideoSample& now = samples[static_cast<std::size_t>(t)];
        std::vector<float> before(static_cast<std::size_t>(3 * S * S));
        RenderSpec spec{S, 0.0, G};
        spec.box = now.box;
        const VideoSample prev = test_.render(clip.sequence, clip.camera, clip.start + t - 1, spec,
                                              before.data(), nullptr, nullptr);
        const baselines::FlowField flow(fine.data() + t * 3 * S * S, before.data(), S);
        const video::PersonBox window = video::crop_of(now.box);
        const double scale = static_cast<double>(S) / window.side;  // crop px per image px
        for (Index k = 0; k < K; ++k) {
          const auto kk = static_cast<std::size_t>(k), a = static_cast<std::size_t>(t * K + k);
          const Eigen::Vector2d x =
              video::map_argmax(pf_maps.data() + (t * K + k) * GG, G, now.box);
          const Eigen::Vector2d v =
              flow.velocity_at((x - Eigen::Vector2d(window.x0, window.y0)) * scale) / scale;
          of_at[a] = x + static_cast<double>(kAhead) * v;
          of_exact_at[a] = x + static_cast<double>(kAhead) * (now.joints[kk] - prev.joints[kk]);
        }
      });
    }
    if (pf_ && !forecast) {
      for (Index k = 0; k < K; ++k) {
        for (Index t = 0; t < L; ++t)
          std::copy_n(pf_maps.begin() + (t * K + k) * GG, GG, joint_maps.begin() + t * GG);
        paths[static_cast<std::size_t>(k)] =
            baselines::viterbi_cells(joint_maps.data(), L, G, o_.viterbi_lambda);
      }
    }
    for (Index t = 0; t < L; ++t) {
      const VideoSample& now = samples[static_cast<std::size_t>(t)];
      // Forecasting scores frame t + 10 on the grid of the box at t.
      const VideoSample scored =
          forecast ? test_.render(clip.sequence, clip.camera, clip.start + t + kAhead, {S, 0.0, G},
                                  nullptr, nullptr, nullptr)
                   : now;
      frame.clip = static_cast<Index>(i);
      frame.frame = t;
      frame.truth = scored.joints;
      frame.normaliser = scored.normaliser;
      frame.crop = images ? fine.data() + t * 3 * S * S : nullptr;
      frame.box = now.box;
      for (Index k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        at(oracle_)[kk] = video::cell_centre(scored.joints[kk], now.box, G);
        if (pf_)
          at(pf_method_)[kk] = video::map_argmax(pf_maps.data() + (t * K + k) * GG, G, now.box);
        if (pf_ && !forecast)
          at(viterbi_method_)[kk] =
              video::cell_pixel(paths[kk][static_cast<std::size_t>(t)], G, now.box);
        for (std::size_t e = 0; e < erds_.size(); ++e)
          at(erd_methods_[e])[kk] =
              video::map_argmax(erds_[e].maps.data() + (t * K + k) * GG, G, now.box);
      }
      if (forecast) {
        const VideoSample before = test_.render(clip.sequence, clip.camera, clip.start + t - 1,
                                                {S, 0.0, G}, nullptr, nullptr, nullptr);
        for (Index k = 0; k < K; ++k) {
          const auto kk = static_cast<std::size_t>(k), a = static_cast<std::size_t>(t * K + k);
          at(nm_exact_)[kk] = now.joints[kk];
          if (pf_) {
            at(of_)[kk] = video::cell_centre(of_at[a], now.box, G);
            at(of_continuous_)[kk] = of_at[a];
            at(of_exact_)[kk] = of_exact_at[a];
          }
          at(cv_exact_)[kk] =
              now.joints[kk] + static_cast<double>(kAhead) * (now.joints[kk] - before.joints[kk]);
        }
      }
      sink.add(frame);
    }
    progress.advance(static_cast<Index>(i + 1));
  }
  progress.end();
}

}  // namespace erd::train
