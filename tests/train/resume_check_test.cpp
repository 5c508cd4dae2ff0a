// The recipe flags a resumed run keeps (train/resume_check.h): a video run's refusal names
// the file, the flag and both values, and a match passes; erd train's tables name the flags
// that differ, in their order, never the run's length; a video run keeps its rendering.
#include "erd/train/resume_check.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::train {
namespace {

// The message of check_kept_flags(kept, file), or "" when it passes.
std::string refusal(const std::vector<KeptFlag>& kept, const std::string& file) {
  try {
    check_kept_flags(kept, file);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    return e.what();
  }
  return "";
}

TEST(ResumeCheck, AMismatchNamesTheFileTheFlagAndBothValues) {
  PoseTrainConfig asked;
  PoseTrainConfig recorded = asked;
  recorded.pool = 3;
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "runs/pf/checkpoint.safetensors"),
            "--resume: runs/pf/checkpoint.safetensors was trained with --pool 3, the flags ask "
            "for 0");
  // The first that differs is the one named.
  recorded.holdout_subject = 9;
  asked.holdout_subject = 6;
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c.safetensors"),
            "--resume: c.safetensors was trained with --holdout-subject 9, the flags ask for 6");
}

TEST(ResumeCheck, AFileWithoutTrainingStateIsRefusedByName) {
  EXPECT_NO_THROW(check_resumable(true, "runs/erd/checkpoint.safetensors"));
  try {
    check_resumable(false, "models/erd.safetensors");
    ADD_FAILURE() << "a final model resumed";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_STREQ(e.what(),
                 "models/erd.safetensors holds no training state (a final model?), cannot resume");
  }
}

TEST(ResumeCheck, AMatchPasses) {
  PoseTrainConfig recorded;
  recorded.holdout_subject = 9;
  recorded.holdout_clips = 20;
  recorded.pool = 170;
  recorded.init = "models/pf.safetensors";
  PoseTrainConfig asked = recorded;
  asked.iterations = 2 * recorded.iterations;  // a resumed run may be extended
  asked.lr.base = 1.0;                         // the run continues its own recipe
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c.safetensors"), "");
  VideoErdTrainConfig erd;
  erd.freeze_encoder = 500;
  erd.encoder_lr_scale = 0.1;
  models::VideoErdConfig net;
  net.reduce = 64;
  EXPECT_EQ(refusal(kept_flags(erd, net, erd, net), "c.safetensors"), "");
  const TrainConfig network;
  EXPECT_TRUE(changed_flags(kept_flags(network, network)).empty());
}

TEST(ResumeCheck, ThePerFrameDetectorsValuesAreSpelledAsItsFlags) {
  PoseTrainConfig asked;
  PoseTrainConfig recorded = asked;
  recorded.init = "models/pf.safetensors";
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c"),
            "--resume: c was trained with --init models/pf.safetensors, the flags ask for random");
  recorded = asked;
  recorded.holdout_steps = 25;
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c"),
            "--resume: c was trained with --clip-steps (of the held-out clips) 25, the flags ask "
            "for 0");
  // The frames of the videos are kept only where the run had a pool.
  recorded = asked;
  recorded.pool_frames = 7;
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c"), "");
  recorded.pool = asked.pool = 170;
  EXPECT_EQ(refusal(kept_flags(recorded, asked), "c"),
            "--resume: c was trained with --pool-frames 7, the flags ask for 50");
}

TEST(ResumeCheck, TheVideoErdsValuesAreSpelledAsItsFlags) {
  const VideoErdTrainConfig tc;
  models::VideoErdConfig recorded, asked;
  asked.no_context = true;
  EXPECT_EQ(refusal(kept_flags(tc, recorded, tc, asked), "c"),
            "--resume: c was trained with --no-context off, the flags ask for on");
  asked = recorded;
  asked.reduce = 64;
  EXPECT_EQ(refusal(kept_flags(tc, recorded, tc, asked), "c"),
            "--resume: c was trained with --reduce 0, the flags ask for 64");
  VideoErdTrainConfig scaled = tc;
  scaled.encoder_lr_scale = 0.25;
  EXPECT_EQ(refusal(kept_flags(tc, recorded, scaled, recorded), "c"),
            "--resume: c was trained with --encoder-lr-scale 1, the flags ask for 0.25");
  // Compared as spelled (%g): scales the message would print alike are the same.
  scaled.encoder_lr_scale = 1.0 + 1e-9;
  EXPECT_EQ(refusal(kept_flags(tc, recorded, scaled, recorded), "c"), "");
}

TEST(ResumeCheck, ErdTrainsTablesNameTheFlagsThatDifferInTheirOrder) {
  const TrainConfig recorded;
  TrainConfig asked = recorded;
  asked.iterations = recorded.iterations + 1;
  asked.seed = 7;
  asked.batch = recorded.batch + 1;
  asked.noise = {{0, 0.5}};
  asked.ac_condition = 5;
  EXPECT_EQ(changed_flags(kept_flags(recorded, asked)),
            (std::vector<std::string>{"--batch", "--noise", "--auto-condition", "--seed"}));
  asked = recorded;
  asked.lr.boundaries = {{100, 0.5}};
  asked.windows.stride = recorded.windows.stride + 1;
  EXPECT_EQ(changed_flags(kept_flags(recorded, asked)),
            (std::vector<std::string>{"--stride", "--lr-drops"}));

  const MlpTrainConfig mlp;
  MlpTrainConfig mlp_asked = mlp;
  mlp_asked.iterations = 1;
  mlp_asked.reverse = false;
  mlp_asked.init = "a.safetensors";
  EXPECT_EQ(changed_flags(kept_flags(mlp, mlp_asked)),
            (std::vector<std::string>{"--mlp-no-reverse", "--init"}));
  const models::MotionMlpConfig net;
  models::MotionMlpConfig net_asked = net;
  net_asked.dct = false;
  net_asked.space = models::MlpSpace::kPositions;
  EXPECT_EQ(changed_flags(kept_flags(net, net_asked)),
            (std::vector<std::string>{"--mlp-no-dct", "--mlp-space"}));
}

TEST(ResumeCheck, FlagValuesAreSpelledAsTheFlagsTakeThem) {
  EXPECT_EQ(flag_text(1500LL), "1500");
  EXPECT_EQ(flag_text(true), "on");
  EXPECT_EQ(flag_text(0.1), "0.1");
  EXPECT_EQ(flag_text(std::vector<std::pair<long long, double>>{{1500, 0.1}, {4500, 0.1}}),
            "1500:0.1,4500:0.1");
  EXPECT_EQ(flag_text(models::MlpSpace::kPositions), "positions");
  const KeptFlag k = kept_flag("--seq", Index{100}, Index{50});
  EXPECT_FALSE(k.same);
  EXPECT_EQ(k.recorded + " " + k.asked, "100 50");
}

TEST(ResumeCheck, AVideoRunKeepsItsRendering) {
  video::RenderOptions asked;
  EXPECT_NO_THROW(check_resumed_rendering("", asked, "c"));  // files from before the rendering
  EXPECT_NO_THROW(check_resumed_rendering(R"({"seed":1})", asked, "c"));
  asked.bone_scale = 0.08;
  try {
    check_resumed_rendering(R"({"seed":1})", asked, "runs/pf/checkpoint.safetensors");
    ADD_FAILURE() << "another rendering was not refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidArgument);
    EXPECT_EQ(std::string(e.what()),
              "--resume: runs/pf/checkpoint.safetensors was rendered with \"default\", the flags "
              "ask for \"bone scale +-0.08\"");
  }
  EXPECT_NO_THROW(
      check_resumed_rendering(R"({"render":"bone scale +-0.08"})", asked, "c.safetensors"));
}

}  // namespace
}  // namespace erd::train
