// File: train/video_erd_training.h
//
// Training the video ERD (models/video_erd.h) as the labeller (targets: the maps of each frame
// seen) or the forecaster (targets: the maps 400 ms = 10 frames at 25 fps ahead, drawn on the
// box of the frame seen), on clips rendered on the fly (train/video_data.h). Each step draws
// `batch` clips (a sequence, a camera, a start) from Rng(seed, iteration), renders their
// `steps` frames at both scales in parallel, with the box drifting smoothly (a tracker's
// jitter), and takes one Adam step on the Euclidean heat-map loss of every frame after
// global-norm clipping. The encoder starts from a trained PF (the paper's setting) or at
// random (its Figure 3), or from a trained labeller (a forecaster). The encoder can be frozen
// for the first steps and then trained at a fraction of the new layers' rate. Everything
// random is a function of (seed, iteration): a resumed run continues exactly.
//
// The model file is safetensors (erd.model = "video-erd") like the PF's: parameters, the
// configuration, and in checkpoints the Adam buffers and the training state.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "erd/io/safetensors.h"
#include "erd/models/video_erd.h"
#include "erd/nn/optim.h"
#include "erd/train/video_data.h"

namespace erd::train {

struct VideoErdTrainConfig {
  Index batch = 4;   // clips per step
  Index steps = 25;  // 25 fps frames per clip (1 s), the LSTM's state reset per clip
  Index ahead = 0;   // 0: labelling; 10: forecasting 400 ms
  long long iterations = 1500;
  nn::StepSchedule lr{3e-4, {{1200, 0.1}}};
  double clip = 25.0;
  double jitter = 0.05;
  std::uint64_t seed = 1;
  std::string init =
      "pf";  // how the network started: "pf", "random" (Figure 3) or "labeller" (recorded)
  // The small-data setting (the paper's FlicMotion run: 170 videos of about 50 frames). With
  // pool > 0 every training clip is cut from one of `pool` fixed videos of `pool_frames`
  // frames (a sequence, a camera and a start drawn once from the seed); 0 draws anywhere.
  Index pool = 0;
  Index pool_frames = 50;
  // The first `freeze_encoder` steps train only the new layers (the encoder, conv1-5, kept
  // as it was), then the encoder too, at encoder_lr_scale times their learning rate.
  long long freeze_encoder = 0;
  double encoder_lr_scale = 1.0;
  // Recorded, for a resume to refuse another choice: the training subject left out of the
  // training data for model selection (0: none) and the number of its clips scored.
  int holdout_subject = 0;
  Index holdout_clips = 0;
};

struct VideoErdStepReport {
  long long iteration;
  double loss;  // per frame
  double grad_norm;
  double lr;
};

class VideoErdTrainer {
 public:
  VideoErdTrainer(models::VideoErd& model, const VideoData& data, VideoErdTrainConfig config);
  VideoErdStepReport step();
  // The clips of step `iteration` (0-based), a function of the seed and the iteration alone.
  std::vector<ClipPick> picks(long long iteration) const;
  bool done() const { return iteration_ >= config_.iterations; }
  long long iteration() const { return iteration_; }
  const VideoErdTrainConfig& config() const { return config_; }
  const nn::Adam& adam() const { return adam_; }
  void restore(long long iteration, nn::Adam adam);
  // The loss per frame and the PCK on a clip set of the training clip length (no parameter
  // change).
  ClipScore score(const VideoClipSet& set);

 private:
  models::VideoErd& model_;
  const VideoData& data_;
  VideoErdTrainConfig config_;
  long long iteration_ = 0;
  nn::Adam adam_;
  std::vector<float> fine_, coarse_, maps_;
  std::vector<ClipPick> pool_;                    // the small-data videos (their first frames)
  std::vector<std::pair<Index, Index>> encoder_;  // models::VideoErd::encoder_ranges
  std::vector<float> before_;                     // the encoder before a step of another rate
};

// The network a run starts from (--init): "random" (Figure 3's control), a PF file (conv1-5,
// with the head also conv6, copied; the input and channels become the PF's), or a video-ERD
// labeller file (every weight copied, so a forecaster starts as the trained labeller; its
// configuration must be `config`). The rest is initialised from Rng(seed).split("init").
struct VideoErdStart {
  std::unique_ptr<models::VideoErd> model;
  std::string init;  // "random", "pf" or "labeller" (VideoErdTrainConfig::init)
};
VideoErdStart start_video_erd(models::VideoErdConfig config, const std::string& init,
                              std::uint64_t seed);

struct VideoErdFileExtras {
  const VideoErdTrainer* trainer = nullptr;  // adds the Adam buffers and the training state
  Index ahead = 0;                           // what the model predicts, when there is no trainer
  std::string provenance;
  io::DType dtype = io::DType::kF32;  // of the parameters (F16/BF16 for shipped models)
};
void save_video_erd(const std::filesystem::path& path, const models::VideoErd& model,
                    const VideoErdFileExtras& extras);

struct VideoErdFile {
  std::unique_ptr<models::VideoErd> model;
  std::optional<VideoErdTrainConfig> train_config;
  Index ahead = 0;  // from the training configuration (labeller 0, forecaster 10)
  long long iteration = 0;
  nn::Adam adam;
  std::string provenance;
};
VideoErdFile load_video_erd(const std::filesystem::path& path);
// The same from parsed bytes (the fuzzer's entry); `source` names them in errors.
VideoErdFile load_video_erd(const io::Safetensors& st, const std::string& source);
bool is_video_erd_file(const std::filesystem::path& path);

}  // namespace erd::train
