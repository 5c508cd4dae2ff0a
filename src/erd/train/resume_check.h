// File: train/resume_check.h
//
// A resumed run continues the recipe its checkpoint records (erd train --resume, erd
// video-train --resume): a recipe flag that asks for another value than the file's would make
// it another run than the one it continues, so it is refused, never silently ignored. A
// KeptFlag is one such flag with the value the file records and the one the flags ask for;
// kept_flags gives each trainer's table of them, in the order messages list them.
//
// The two commands refuse differently. erd train names every differing flag that the
// command was given (changed_flags; which flags were given is the CLI's to know); erd
// video-train refuses the first that differs, naming the file and both values
// (check_kept_flags), and also a rendering other than the one the run was trained on.
//
//   check_kept_flags(kept_flags(*resumed.train_config, asked), file);
//   // --resume: runs/pf/checkpoint.safetensors was trained with --pool 3, the flags ask for 0
#pragma once

#include <concepts>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "erd/models/motion_mlp.h"
#include "erd/models/video_erd.h"
#include "erd/train/mlp_training.h"
#include "erd/train/pose_training.h"
#include "erd/train/trainer.h"
#include "erd/train/video_erd_training.h"
#include "erd/video/render_options.h"

namespace erd::train {

struct KeptFlag {
  std::string flag;             // as messages name it: "--pool", "--clip-steps (of the ...)"
  bool same = true;             // the recorded value is the asked one
  std::string recorded, asked;  // as the flag spells them
};

// A value as a flag spells it: integers in decimal, doubles as %g, a switch "on" or "off", a
// schedule "ITERATION:VALUE,...", a space "expmap" or "positions".
template <std::integral T>
std::string flag_text(T v) {
  return std::to_string(v);
}
std::string flag_text(bool v);
std::string flag_text(double v);
std::string flag_text(const std::string& v);
std::string flag_text(const std::vector<std::pair<long long, double>>& schedule);
std::string flag_text(models::MlpSpace space);

// Compared as T compares (so a spelled value passed as a string compares as spelled).
template <typename T>
KeptFlag kept_flag(std::string flag, const T& recorded, const T& asked) {
  return {std::move(flag), recorded == asked, flag_text(recorded), flag_text(asked)};
}

// erd train, the ERD family: its recipe but its length (--iterations), which a resumed run
// may extend. The architecture flags are the CLI's to compare (it makes the configuration).
std::vector<KeptFlag> kept_flags(const TrainConfig& recorded, const TrainConfig& asked);
// erd train, the MLP: its recipe but its length, and its model configuration (--mlp-*; also
// what a fine-tune must not ask to change).
std::vector<KeptFlag> kept_flags(const MlpTrainConfig& recorded, const MlpTrainConfig& asked);
std::vector<KeptFlag> kept_flags(const models::MotionMlpConfig& recorded,
                                 const models::MotionMlpConfig& asked);
// erd video-train, the per-frame detector: its held-out subject and clips (their frames),
// its pool (the frames of its videos where it has one) and what it fine-tunes.
std::vector<KeptFlag> kept_flags(const PoseTrainConfig& recorded, const PoseTrainConfig& asked);
// erd video-train, the video ERD: its held-out subject and clips, its encoder's freezing and
// learning-rate scale, and its network's --reduce and --no-context (of the networks' configs,
// only those two are read).
std::vector<KeptFlag> kept_flags(const VideoErdTrainConfig& recorded,
                                 const models::VideoErdConfig& recorded_model,
                                 const VideoErdTrainConfig& asked,
                                 const models::VideoErdConfig& asked_model);

// kInvalidArgument unless the file to resume holds its training state (a final model file,
// written by erd export or as best.safetensors, holds parameters only).
void check_resumable(bool has_train_state, const std::filesystem::path& file);

// The flags of `kept` whose values differ, in its order.
std::vector<std::string> changed_flags(const std::vector<KeptFlag>& kept);
// kInvalidArgument on the first flag of `kept` whose values differ: "--resume: FILE was
// trained with FLAG RECORDED, the flags ask for ASKED".
void check_kept_flags(const std::vector<KeptFlag>& kept, const std::filesystem::path& file);

// A resumed video run keeps its rendering: kInvalidArgument unless `asked` is the one that
// `provenance` (the checkpoint's erd.provenance; "" or no "render": the default) records.
void check_resumed_rendering(const std::string& provenance, const video::RenderOptions& asked,
                             const std::filesystem::path& file);

}  // namespace erd::train
