#include "erd/train/resume_check.h"

#include <cstdio>

#include "erd/core/error.h"
#include "erd/io/json.h"

namespace erd::train {

std::string flag_text(bool v) { return v ? "on" : "off"; }

std::string flag_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

std::string flag_text(const std::string& v) { return v; }

std::string flag_text(const std::vector<std::pair<long long, double>>& schedule) {
  std::string text;
  for (const auto& [iteration, value] : schedule)
    text += (text.empty() ? "" : ",") + std::to_string(iteration) + ":" + flag_text(value);
  return text;
}

std::string flag_text(models::MlpSpace space) {
  return space == models::MlpSpace::kPositions ? "positions" : "expmap";
}

std::vector<KeptFlag> kept_flags(const TrainConfig& recorded, const TrainConfig& asked) {
  const auto auto_condition = [](const TrainConfig& c) {
    return flag_text(c.ac_ground_truth) + ":" + flag_text(c.ac_condition);
  };
  return {kept_flag("--batch", recorded.batch, asked.batch),
          kept_flag("--seq", recorded.windows.length, asked.windows.length),
          kept_flag("--stride", recorded.windows.stride, asked.windows.stride),
          kept_flag("--optimizer", recorded.optimizer, asked.optimizer),
          kept_flag("--momentum", recorded.momentum, asked.momentum),
          kept_flag("--lr", recorded.lr.base, asked.lr.base),
          kept_flag("--lr-drops", recorded.lr.boundaries, asked.lr.boundaries),
          kept_flag("--clip", recorded.clip, asked.clip),
          kept_flag("--noise", recorded.noise, asked.noise),
          kept_flag("--posture-jitter", recorded.posture_jitter, asked.posture_jitter),
          kept_flag("--auto-condition", auto_condition(recorded), auto_condition(asked)),
          kept_flag("--seed", recorded.seed, asked.seed),
          kept_flag("--init", recorded.init, asked.init)};
}

std::vector<KeptFlag> kept_flags(const MlpTrainConfig& recorded, const MlpTrainConfig& asked) {
  return {kept_flag("--batch", recorded.batch, asked.batch),
          kept_flag("--lr", recorded.lr.base, asked.lr.base),
          kept_flag("--lr-drops", recorded.lr.boundaries, asked.lr.boundaries),
          kept_flag("--weight-decay", recorded.weight_decay, asked.weight_decay),
          kept_flag("--mlp-no-reverse", !recorded.reverse, !asked.reverse),
          kept_flag("--seed", recorded.seed, asked.seed),
          kept_flag("--mlp-rollout", recorded.rollout, asked.rollout),
          kept_flag("--init", recorded.init, asked.init)};
}

std::vector<KeptFlag> kept_flags(const models::MotionMlpConfig& recorded,
                                 const models::MotionMlpConfig& asked) {
  return {kept_flag("--mlp-blocks", recorded.blocks, asked.blocks),
          kept_flag("--mlp-observed", recorded.observed, asked.observed),
          kept_flag("--mlp-predicted", recorded.predicted, asked.predicted),
          kept_flag("--mlp-no-dct", !recorded.dct, !asked.dct),
          kept_flag("--mlp-no-norm", !recorded.layer_norm, !asked.layer_norm),
          kept_flag("--mlp-no-residual", !recorded.residual_output, !asked.residual_output),
          kept_flag("--mlp-velocity-weight", recorded.velocity_weight, asked.velocity_weight),
          kept_flag("--mlp-space", recorded.space, asked.space)};
}

namespace {

// What both video tasks hold out for model selection (docs/spec/validation.md).
std::vector<KeptFlag> kept_holdout(int recorded_subject, Index recorded_clips, int asked_subject,
                                   Index asked_clips) {
  return {kept_flag("--holdout-subject", recorded_subject, asked_subject),
          kept_flag("--holdout-clips", recorded_clips, asked_clips)};
}

}  // namespace

std::vector<KeptFlag> kept_flags(const PoseTrainConfig& recorded, const PoseTrainConfig& asked) {
  std::vector<KeptFlag> kept = kept_holdout(recorded.holdout_subject, recorded.holdout_clips,
                                            asked.holdout_subject, asked.holdout_clips);
  kept.push_back(kept_flag("--clip-steps (of the held-out clips)", recorded.holdout_steps,
                           asked.holdout_steps));
  kept.push_back(kept_flag("--pool", recorded.pool, asked.pool));
  if (recorded.pool > 0)
    kept.push_back(kept_flag("--pool-frames", recorded.pool_frames, asked.pool_frames));
  // A run from the model's own initialisation records no file.
  const auto init = [](const PoseTrainConfig& c) {
    return c.init.empty() ? std::string("random") : c.init;
  };
  kept.push_back(kept_flag("--init", init(recorded), init(asked)));
  return kept;
}

std::vector<KeptFlag> kept_flags(const VideoErdTrainConfig& recorded,
                                 const models::VideoErdConfig& recorded_model,
                                 const VideoErdTrainConfig& asked,
                                 const models::VideoErdConfig& asked_model) {
  std::vector<KeptFlag> kept = kept_holdout(recorded.holdout_subject, recorded.holdout_clips,
                                            asked.holdout_subject, asked.holdout_clips);
  kept.push_back(kept_flag("--freeze-encoder", recorded.freeze_encoder, asked.freeze_encoder));
  // Compared as spelled: two scales the message would print alike are not refused.
  kept.push_back(kept_flag("--encoder-lr-scale", flag_text(recorded.encoder_lr_scale),
                           flag_text(asked.encoder_lr_scale)));
  kept.push_back(kept_flag("--reduce", recorded_model.reduce, asked_model.reduce));
  kept.push_back(kept_flag("--no-context", recorded_model.no_context, asked_model.no_context));
  return kept;
}

std::vector<std::string> changed_flags(const std::vector<KeptFlag>& kept) {
  std::vector<std::string> changed;
  for (const KeptFlag& k : kept)
    if (!k.same) changed.push_back(k.flag);
  return changed;
}

void check_resumable(bool has_train_state, const std::filesystem::path& file) {
  ERD_CHECK(has_train_state, ErrorKind::kInvalidArgument, file.string(),
            " holds no training state (a final model?), cannot resume");
}

void check_kept_flags(const std::vector<KeptFlag>& kept, const std::filesystem::path& file) {
  for (const KeptFlag& k : kept)
    ERD_CHECK(k.same, ErrorKind::kInvalidArgument, "--resume: ", file.string(),
              " was trained with ", k.flag, " ", k.recorded, ", the flags ask for ", k.asked);
}

void check_resumed_rendering(const std::string& provenance, const video::RenderOptions& asked,
                             const std::filesystem::path& file) {
  std::string recorded = "default";
  if (!provenance.empty()) {
    const io::JsonValue p = io::parse_json(provenance, file.string());
    if (const io::JsonValue* r = p.find("render")) recorded = r->as_string();
  }
  ERD_CHECK(recorded == asked.describe(), ErrorKind::kInvalidArgument, "--resume: ", file.string(),
            " was rendered with \"", recorded, "\", the flags ask for \"", asked.describe(), "\"");
}

}  // namespace erd::train
