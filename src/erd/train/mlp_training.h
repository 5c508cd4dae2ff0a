// File: train/mlp_training.h
//
// Training the all-MLP model (models/motion_mlp.h) and its model file. The data are raw
// exp-map values of the predicted dims (the used dims without the root's six) of 25 fps
// streams (both phases); every window of observed + predicted frames is a training case.
// Each step draws `batch` windows uniformly with replacement from Rng(seed, iteration), each
// reversed in time with probability 1/2 when `reverse` is set (siMLPe's augmentation),
// and takes one Adam step with L2 weight decay added to the gradient (PyTorch's Adam
// weight_decay) under a step learning-rate schedule. Everything random is a function of
// (seed, iteration), so a resumed run continues exactly.
//
// rollout > 1 trains on the model's own predictions the way evaluation uses them: a window
// holds observed + rollout * predicted frames, and pass k observes the last `observed` frames
// of the window's first `observed` frames followed by passes 1..k-1's predictions, scored
// against the next `predicted` true frames. The predictions fed back are held fixed (no
// gradient flows through them into the earlier passes), and the step's loss and gradient are
// the mean over the passes. rollout = 1 is the plain one-pass step.
//
// The file is safetensors: the parameters under their names, norm.* (norm.dims_to_use are
// the predicted dims; the mean fills the dims the model does not predict), the Adam buffers
// in a checkpoint, the configurations and the iteration in metadata.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "erd/core/frames.h"
#include "erd/data/normalization.h"
#include "erd/data/streams.h"
#include "erd/io/safetensors.h"
#include "erd/models/motion_mlp.h"
#include "erd/nn/optim.h"

namespace erd::train {

struct MlpTrainConfig {
  Index batch = 256;
  long long iterations = 40000;
  nn::StepSchedule lr{3e-4, {{30000, 1.0 / 30.0}}};  // siMLPe: 3e-4, then 1e-5
  double weight_decay = 1e-4;
  bool reverse = true;
  std::uint64_t seed = 1;
  Index rollout = 1;  // passes per training window (see above)
  // The model file whose parameters the run started from (a fine-tune), or empty for the
  // model's own initialisation. Recorded, not read, by the trainer.
  std::string init;
};

struct MlpStepReport {
  long long iteration;  // steps done after this one
  double loss;
  double grad_norm;  // of the loss gradient, before weight decay
  double lr;
};

class MlpTrainer {
 public:
  // streams: [n, dims] raw values of the predicted dims; those shorter than one window are
  // skipped. Throws kInvalidArgument when no stream holds a window.
  MlpTrainer(models::MotionMlp& model, std::shared_ptr<const data::Streams> streams,
             MlpTrainConfig config);
  MlpTrainer(models::MotionMlp& model, std::vector<Frames> streams, MlpTrainConfig config)
      : MlpTrainer(model, std::make_shared<const data::MemoryStreams>(std::move(streams)),
                   std::move(config)) {}
  MlpStepReport step();
  bool done() const { return iteration_ >= config_.iterations; }
  long long iteration() const { return iteration_; }
  const MlpTrainConfig& config() const { return config_; }
  Index windows() const { return static_cast<Index>(windows_.size()); }
  nn::Adam& adam() { return adam_; }
  const nn::Adam& adam() const { return adam_; }
  void restore(long long iteration, nn::Adam adam);

 private:
  models::MotionMlp& model_;
  std::shared_ptr<const data::Streams> streams_;
  MlpTrainConfig config_;
  std::vector<std::pair<Index, Index>> windows_;  // (stream, first frame)
  long long iteration_ = 0;
  nn::Adam adam_;
  // seq_: [observed + rollout * predicted, share, D], the observed frames followed by each
  // pass's prediction, so pass k's input is the contiguous run starting at frame
  // (k - 1) * predicted; y_: [rollout * predicted, share, D], the true future.
  FloatBuffer seq_, y_;
  std::vector<float> rows_;  // one window's frames as read
};

// The frames one training window spans: observed + rollout * predicted.
Index mlp_window_frames(const models::MotionMlpConfig& model, const MlpTrainConfig& train);

// The predicted dims of a training set's statistics: used dims without the root (0-5).
std::vector<Index> mlp_dims(const data::NormStats& norm);
// The statistics an MLP file keeps of its training data's `norm`: the training mean for the
// dims it does not predict (ignored), and the predicted dims (mlp_dims) as used.
data::NormStats mlp_norm_stats(const data::NormStats& norm);
// [n, 99] -> [n, dims.size()].
Frames select_dims(const Frames& frames, const std::vector<Index>& dims);
// The values a model of `config` reads from [n, 99] raw frames: the predicted dims
// (norm.used) of exp maps, or the 22 predicted joints' root-relative positions in metres.
inline constexpr float kMetresPerMm = 1e-3f;
Frames mlp_values(const models::MotionMlpConfig& config, const data::NormStats& norm,
                  const Frames& frames);
// The model as a predictor: observed [n, 99] raw frames in, [n_future, 99] out, the dims it
// does not predict (norm.ignored, the root among them) set to the training mean. A position
// model returns [n_future, 96] root-relative positions in mm (eval/predictor.h).
Frames mlp_predict(models::MotionMlp& model, const data::NormStats& norm, const Frames& observed,
                   Index n_future);
// The same for an ensemble (models::generate_mean); one member is the call above.
Frames mlp_predict(std::span<models::MotionMlp* const> members, const data::NormStats& norm,
                   const Frames& observed, Index n_future);

struct MlpFileExtras {
  const MlpTrainer* trainer = nullptr;  // adds the Adam buffers and the training state
  std::string provenance;               // JSON text, optional
  io::DType dtype = io::DType::kF32;    // of the parameters (F16/BF16 for shipped models)
};
void save_mlp(const std::filesystem::path& path, const models::MotionMlp& model,
              const data::NormStats& norm, const MlpFileExtras& extras);

inline constexpr std::size_t kMaxEnsemble = 16;
// An ensemble file (erd.ensemble = N >= 2) holds N models of one configuration, each
// member's parameters under "member<k>." before their names, one set of statistics, no
// training state; erd export --model a,b,... writes one (save_mlp_ensemble).
void save_mlp_ensemble(const std::filesystem::path& path,
                       std::span<const models::MotionMlp* const> members,
                       const data::NormStats& norm, const std::string& provenance, io::DType dtype);

struct MlpFile {
  // One model, or the members of an ensemble file in their order.
  std::vector<std::unique_ptr<models::MotionMlp>> models;
  models::MotionMlp& model() { return *models.front(); }
  const models::MotionMlp& model() const { return *models.front(); }
  std::vector<models::MotionMlp*> members() const;
  data::NormStats norm;
  std::optional<MlpTrainConfig> train_config;
  long long iteration = 0;
  nn::Adam adam;  // empty when the file has no optimiser state
  std::string provenance;
};
MlpFile load_mlp(const std::filesystem::path& path);
// The same from a file already parsed (the fuzzer, tools); `source` names it in errors.
MlpFile load_mlp(const io::Safetensors& st, const std::string& source);
// Whether a safetensors file is an MLP model file (erd.model = "mlp").
bool is_mlp_file(const std::filesystem::path& path);

}  // namespace erd::train
