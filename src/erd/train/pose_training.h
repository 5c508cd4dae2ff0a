// File: train/pose_training.h
//
// Training the per-frame detector of the video tasks (models/pose_cnn.h) on crops rendered on
// the fly (train/video_data.h), and its model file. Each step draws `batch` samples (a
// sequence, one of the four cameras, a frame) from Rng(seed, iteration), renders them in
// parallel with the box jittered, and takes one Adam step on the Euclidean heat-map loss,
// after global-norm clipping, under a step learning-rate schedule. Everything random is a
// function of (seed, iteration), so a resumed run continues exactly.
//
// The file is safetensors: the parameters of both scales under their names, the Adam buffers
// in a checkpoint, the configurations and the iteration in metadata (erd.model = "pose-cnn").
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/models/pose_cnn.h"
#include "erd/nn/optim.h"
#include "erd/train/video_data.h"

namespace erd::train {

struct PoseTrainConfig {
  Index batch = 16;
  long long iterations = 6000;
  nn::StepSchedule lr{1e-3, {{4500, 0.1}}};
  double clip = 25.0;
  double jitter = 0.05;
  std::uint64_t seed = 1;
  // Recorded, for a resume to refuse another choice: the training subject left out of the
  // training data for model selection (0: none), the number of its clips scored and their
  // frames (the ERDs' clip length, so that the PF is scored on the same crops).
  int holdout_subject = 0;
  Index holdout_clips = 0;
  Index holdout_steps = 0;
  // pool > 0: every crop is a frame of one of the small-data videos of train::small_data_videos
  // (pool videos of pool_frames frames, the video ERD's of the same seed); 0: any frame.
  Index pool = 0;
  Index pool_frames = 50;
  // The model file the run fine-tunes (recorded, not read, by the trainer), or empty for a
  // run from the model's own initialisation.
  std::string init;
};

// One training crop: a frame of a sequence seen by a camera.
struct CropPick {
  Index sequence, frame;
  int camera;
};

struct PoseStepReport {
  long long iteration;
  double loss;
  double grad_norm;
  double lr;
};

class PoseTrainer {
 public:
  PoseTrainer(models::TwoScalePoseCnn& model, const VideoData& data, PoseTrainConfig config);
  PoseStepReport step();
  bool done() const { return iteration_ >= config_.iterations; }
  long long iteration() const { return iteration_; }
  const PoseTrainConfig& config() const { return config_; }
  nn::Adam& adam() { return adam_; }
  const nn::Adam& adam() const { return adam_; }
  void restore(long long iteration, nn::Adam adam);
  // The crops of step `iteration` (0-based), a function of the seed and the iteration alone.
  std::vector<CropPick> picks(long long iteration) const;
  // The loss per crop and the PCK of every frame of a clip set, in batches of `batch` crops
  // (no parameter change).
  ClipScore score(const VideoClipSet& set);

 private:
  models::TwoScalePoseCnn& model_;
  const VideoData& data_;
  PoseTrainConfig config_;
  long long iteration_ = 0;
  nn::Adam adam_;
  std::vector<float> fine_, coarse_, maps_;
  std::vector<ClipPick> pool_;  // the small-data videos (their first frames)
};

struct PoseFileExtras {
  const PoseTrainer* trainer = nullptr;  // adds the Adam buffers and the training state
  std::string provenance;
  io::DType dtype = io::DType::kF32;  // of the parameters (F16/BF16 for shipped models)
};
void save_pose_model(const std::filesystem::path& path, const models::TwoScalePoseCnn& model,
                     const PoseFileExtras& extras);

struct PoseFile {
  std::unique_ptr<models::TwoScalePoseCnn> model;
  std::optional<PoseTrainConfig> train_config;
  long long iteration = 0;
  nn::Adam adam;
  std::string provenance;
};
// An upper bound of the parameters of a two-scale detector (or of its encoders), computed
// without allocating: the loaders check it against the file's size first.
Index two_scale_parameter_bound(Index joints, const std::array<Index, 5>& channels);
PoseFile load_pose_model(const std::filesystem::path& path);
// The same from parsed bytes (the fuzzer's entry); `source` names them in errors.
PoseFile load_pose_model(const io::Safetensors& st, const std::string& source);

// The five conv layers' channels of a detector or an encoder configuration, as JSON and back
// (bounded: 1 .. 4096 each), shared by the PF's and the video ERD's files.
io::JsonValue conv_channels_json(const std::array<Index, 5>& channels);
std::array<Index, 5> conv_channels_from(const io::JsonReader& v);
bool is_pose_model_file(const std::filesystem::path& path);

}  // namespace erd::train
