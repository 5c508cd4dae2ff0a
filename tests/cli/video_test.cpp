// End-to-end tests of the video commands on the real mocap: render crops, train a tiny
// per-frame detector for a few steps and resume it, and score it with PCK, VITERBI and the
// Oracle.
#include <string>

#include <gtest/gtest.h>

#include "erd/io/image.h"

#include "tests/test_util.h"

namespace erd {
namespace {

TEST(CliVideo, RenderTrainResumeAndEvaluateOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string erd = std::string(ERD_BINARY) + " --threads 1 ";
  const std::string data = " --data " + dir.string();
  std::string log;
  const auto png = tmp.path() / "crops.png";
  ASSERT_EQ(
      erd::testing::run_command(
          erd + "video-render" + data + " --count 3 --size 64 --maps --out " + png.string(), &log),
      0)
      << log;
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  const std::string run = (tmp.path() / "pf").string();
  const std::string train = erd + "-q video-train" + data +
                            " --actions walking --input 48 --batch 2 --checkpoint-every 2 --out " +
                            run;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 2", &log), 0) << log;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 4 --resume", &log), 0) << log;
  const std::string csv = erd::testing::read_text(tmp.path() / "pf/log.csv");
  EXPECT_NE(csv.find("\n4,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\n5,"), std::string::npos);
  // An existing run is not overwritten without --resume.
  EXPECT_NE(erd::testing::run_command(train + " --iterations 4", &log), 0);
  ASSERT_EQ(erd::testing::run_command(erd + "-q video-eval" + data + " --model " + run +
                                          "/checkpoint.safetensors --actions walking --clip 5 "
                                          "--clip-every 1000",
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("| PF | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| VITERBI | ankles |"), std::string::npos) << log;
  EXPECT_NE(log.find("| Oracle | all |"), std::string::npos) << log;
  ASSERT_EQ(
      erd::testing::run_command(erd + "-q video-eval --task forecast" + data + " --model " + run +
                                    "/checkpoint.safetensors --actions walking --clip 5 "
                                    "--clip-every 1000",
                                &log),
      0)
      << log;
  EXPECT_NE(log.find("| NM | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| CV-exact | knees |"), std::string::npos) << log;
}

TEST(CliVideo, VideoErdTrainsResumesExportsAndIsScoredOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string erd = std::string(ERD_BINARY) + " --threads 1 ";
  const std::string data = " --data " + dir.string() + " --actions walking";
  std::string log;
  const std::string pf = (tmp.path() / "pf").string();
  ASSERT_EQ(
      erd::testing::run_command(
          erd + "-q video-train" + data + " --input 64 --batch 1 --iterations 1 --out " + pf, &log),
      0)
      << log;
  // The labeller starts from the detector; a tiny LSTM and decoder keep it fast.
  const std::string label = (tmp.path() / "label").string();
  const std::string train =
      erd + "-q video-train --task label" + data + " --init " + pf +
      "/checkpoint.safetensors --clips 1 --clip-steps 3 --hidden 8 --decoder 8 "
      "--test-clips 1 --validate-every 1 --checkpoint-every 1 --out " +
      label;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 2", &log), 0) << log;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 3 --resume", &log), 0) << log;
  const std::string csv = erd::testing::read_text(tmp.path() / "label/test.csv");
  EXPECT_NE(csv.find("\n3,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("\n4,"), std::string::npos) << csv;
  const std::string half = (tmp.path() / "label.safetensors").string();
  ASSERT_EQ(
      erd::testing::run_command(
          erd + "export --half --model " + label + "/checkpoint.safetensors --out " + half, &log),
      0)
      << log;
  const std::string scored = erd + "-q video-eval" + data + " --model " + pf +
                             "/checkpoint.safetensors --clip 4 --clip-every 1000";
  ASSERT_EQ(
      erd::testing::run_command(
          scored + " --erd " + half + " --results " + tmp.path().string() + " --name lab", &log),
      0)
      << log;
  EXPECT_NE(log.find("| ERD | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| PF confused, ERD right |"), std::string::npos) << log;
  {
    // The confusion rates are over the 12 limb joints of every crop (not the head and neck).
    const std::size_t crops_at = log.find(" crops ("), limbs_at = log.find(" limb joints scored");
    ASSERT_NE(crops_at, std::string::npos);
    ASSERT_NE(limbs_at, std::string::npos);
    const long crops = std::stol(log.substr(log.rfind('\n', crops_at) + 1));
    const long limbs = std::stol(log.substr(log.rfind(' ', limbs_at - 1) + 1));
    EXPECT_EQ(limbs, 12 * crops) << log;
  }
  // The PCK curves of the CSV as a picture (Figure 4).
  const auto png = tmp.path() / "pck.png";
  ASSERT_EQ(erd::testing::run_command(erd + "plot --pck " + (tmp.path() / "lab.csv").string() +
                                          " --joints knees --out " + png.string(),
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("plot: 4 curves"), std::string::npos) << log;  // PF, VITERBI, ERD, Oracle
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  // Several ERDs in one pass, under their own names; the names must match the files.
  ASSERT_EQ(erd::testing::run_command(
                scored + " --erd " + half + "," + half + " --erd-names first,second", &log),
            0)
      << log;
  EXPECT_NE(log.find("| second | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| PF confused, first right |"), std::string::npos) << log;
  EXPECT_NE(erd::testing::run_command(scored + " --erd " + half + " --erd-names a,b", &log), 0);
  EXPECT_NE(log.find("2 names for 1 --erd files"), std::string::npos) << log;
  // A labeller cannot be scored as a forecaster.
  EXPECT_NE(erd::testing::run_command(scored + " --task forecast --erd " + half, &log), 0);
  EXPECT_NE(log.find("needs a forecaster"), std::string::npos) << log;
  // The forecaster from a random encoder, with the per-frame head, scored beside NM and OF.
  const std::string forecast = (tmp.path() / "forecast").string();
  ASSERT_EQ(erd::testing::run_command(
                erd + "-q video-train --task forecast --init random --head --input 64" + data +
                    " --clips 1 --clip-steps 2 --hidden 8 --decoder 8 --test-clips 1 "
                    "--iterations 1 --out " +
                    forecast,
                &log),
            0)
      << log;
  // Figure 8's frames: one row of four 2x panels (ERD, NM, OF, truth) for each of the clips
  // (fewer than six here), the middle frame of each.
  const auto frames = (tmp.path() / "forecasts.png").string();
  ASSERT_EQ(erd::testing::run_command(scored + " --task forecast --erd " + forecast +
                                          "/checkpoint.safetensors --forecasts " + frames,
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("| ERD | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| OF | ankles |"), std::string::npos) << log;
  EXPECT_NE(log.find("| OF-exact-flow | all |"), std::string::npos) << log;
  const io::Image sheet = io::read_png(frames);
  EXPECT_EQ(sheet.width(), 4 * 2 * 64);
  EXPECT_GT(sheet.height(), 0);
  EXPECT_EQ(sheet.height() % (2 * 64), 0);
  EXPECT_LE(sheet.height(), 6 * 2 * 64);
  // Only a forecast with a PF and an ERD has them.
  EXPECT_NE(erd::testing::run_command(scored + " --erd " + half + " --forecasts " + frames, &log),
            0);
  EXPECT_NE(log.find("--forecasts needs --task forecast"), std::string::npos) << log;
}

// The rendering options: video-render takes them, bad values are usage errors (exit 2), and a
// resumed training run must ask for the rendering it was started with.
TEST(CliVideo, RenderingOptionsRenderAndAResumedRunKeepsItsRenderingOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string erd = std::string(ERD_BINARY) + " --threads 1 ";
  const std::string data = " --data " + dir.string();
  const std::string options = " --furniture --bone-scale 0.08 --blur-samples 2 --tracker-box";
  std::string log;
  const auto png = (tmp.path() / "seated.png").string();
  ASSERT_EQ(erd::testing::run_command(erd + "video-render" + data +
                                          " --subject 9 --action sitting --count 2 --size 48" +
                                          options + " --out " + png,
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("rendering: furniture, bone scale +-0.08, blur 2 samples, tracker box"),
            std::string::npos)
      << log;
  EXPECT_EQ(erd::testing::run_command(
                erd + "video-render" + data + " --blur-samples 0 --out " + png, &log),
            2);
  EXPECT_EQ(erd::testing::run_command(
                erd + "video-render" + data + " --bone-scale 0.5 --out " + png, &log),
            2);
  const std::string run = (tmp.path() / "pf").string();
  const std::string train = erd + "-q video-train" + data +
                            " --actions sitting --input 48 --batch 1 --checkpoint-every 1 --out " +
                            run;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 1 --bone-scale 0.08", &log), 0) << log;
  EXPECT_NE(erd::testing::run_command(train + " --iterations 2 --resume", &log), 0);
  EXPECT_NE(log.find("was rendered with \"bone scale +-0.08\""), std::string::npos) << log;
  ASSERT_EQ(erd::testing::run_command(train + " --iterations 2 --resume --bone-scale 0.08", &log),
            0)
      << log;
}

// Held-out model selection and the recipe options, on synthetic mocap (tests/test_util.h's
// motion in the H3.6M text format): a run resumed halfway ends with the same checkpoint, best
// model and holdout.csv as one run straight through, for the PF and for a labeller with every
// new option; best.safetensors holds the parameters of the best row of holdout.csv; a resume
// refuses another held-out subject or option; the test subject's loss is opt-in and says so;
// a forecaster starts from the labeller's file.
TEST(CliVideo, HeldOutSelectionAndTheRecipeOptionsResumeExactly) {
  erd::testing::TempDir tmp;
  for (int s : {1, 6, 9, 5})
    erd::testing::write_text(tmp.path() / "h36m" / ("S" + std::to_string(s)) / "walking_1.txt",
                             erd::testing::synthetic_h36m_text(400, 0.3 * s));
  const std::string erd = std::string(ERD_BINARY) + " --threads 1 ";
  const std::string data = " --data " + (tmp.path() / "h36m").string() + " --actions walking";
  const auto run_dir = [&](const std::string& name) { return (tmp.path() / name).string(); };
  const std::string common =
      " --clip-steps 3 --holdout-clips 2 --validate-every 1 --checkpoint-every 1";
  const std::string held = " --holdout-subject 9" + common;
  std::string log;
  const auto same_runs = [&](const std::string& train, const std::string& a, const std::string& b) {
    ASSERT_EQ(erd::testing::run_command(train + " --iterations 4 --out " + run_dir(a), &log), 0)
        << log;
    ASSERT_EQ(erd::testing::run_command(train + " --iterations 2 --out " + run_dir(b), &log), 0)
        << log;
    ASSERT_EQ(
        erd::testing::run_command(train + " --iterations 4 --resume --out " + run_dir(b), &log), 0)
        << log;
    for (const char* file : {"checkpoint.safetensors", "best.safetensors", "holdout.csv"})
      EXPECT_EQ(erd::testing::read_text(tmp.path() / a / file),
                erd::testing::read_text(tmp.path() / b / file))
          << file;
  };
  const std::string pf = erd + "-q video-train" + data + held + " --input 64 --batch 2";
  same_runs(pf, "pf", "pf-resumed");
  const std::string init = " --init " + run_dir("pf") + "/checkpoint.safetensors";
  // The PF fine-tuned on a small-data pool (Figure 7's PF) resumes exactly, and keeps both.
  const std::string small = " --pool 3 --pool-frames 20";
  same_runs(pf + init + small, "pf-small", "pf-small-resumed");
  EXPECT_EQ(erd::testing::run_command(
                pf + init + " --iterations 5 --resume --out " + run_dir("pf-small"), &log),
            2);
  EXPECT_NE(log.find("was trained with --pool 3, the flags ask for 0"), std::string::npos) << log;
  EXPECT_EQ(erd::testing::run_command(
                pf + small + " --iterations 5 --resume --out " + run_dir("pf-small"), &log),
            2);
  EXPECT_NE(log.find("was trained with --init " + run_dir("pf")), std::string::npos) << log;
  // The fine-tune starts from the file: its first checkpoint differs from a fresh run's.
  ASSERT_EQ(
      erd::testing::run_command(pf + small + " --iterations 1 --out " + run_dir("pf-fresh"), &log),
      0)
      << log;
  EXPECT_NE(erd::testing::read_text(tmp.path() / "pf-fresh" / "checkpoint.safetensors"),
            erd::testing::read_text(tmp.path() / "pf-small-resumed" / "checkpoint.safetensors"));
  const std::string recipe =
      " --clips 1 --hidden 8 --decoder 8 --reduce 3 --freeze-encoder 3 --encoder-lr-scale 0.5";
  const std::string label = erd + "-q video-train --task label" + data + init + recipe;
  same_runs(label + held, "label", "label-resumed");
  EXPECT_FALSE(
      std::filesystem::exists(tmp.path() / "label/test.csv"));  // the test subject is opt-in

  // best.safetensors: the parameters of the best row (the highest PCK, then the lowest loss,
  // the earliest of equals), the same file as a run stopped there and exported.
  const std::string rows = erd::testing::read_text(tmp.path() / "label/holdout.csv");
  ASSERT_EQ(rows.substr(0, rows.find('\n')), "iteration,holdout_loss,holdout_pck_0.2");
  long long best = -1;
  double best_loss = 0, best_pck = -1;
  for (std::size_t at = rows.find('\n') + 1; at < rows.size(); at = rows.find('\n', at) + 1) {
    const long long it = std::stoll(rows.substr(at));
    const std::size_t c1 = rows.find(',', at), c2 = rows.find(',', c1 + 1);
    const double loss = std::stod(rows.substr(c1 + 1)), pck = std::stod(rows.substr(c2 + 1));
    if (pck > best_pck || (pck == best_pck && loss < best_loss)) {
      best = it;
      best_loss = loss;
      best_pck = pck;
    }
  }
  ASSERT_GE(best, 1) << rows;
  ASSERT_EQ(erd::testing::run_command(label + held + " --iterations " + std::to_string(best) +
                                          " --out " + run_dir("label-short"),
                                      &log),
            0)
      << log;
  ASSERT_EQ(erd::testing::run_command(erd + "export --model " + run_dir("label-short") +
                                          "/checkpoint.safetensors --out " +
                                          run_dir("exported.safetensors"),
                                      &log),
            0)
      << log;
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "exported.safetensors"),
            erd::testing::read_text(tmp.path() / "label/best.safetensors"))
      << "best at " << best << " of\n"
      << rows;
  ASSERT_EQ(erd::testing::run_command(
                erd + "info --model " + run_dir("label") + "/best.safetensors", &log),
            0)
      << log;
  EXPECT_NE(log.find("\"reduce\":3"), std::string::npos) << log;
  EXPECT_NE(log.find("\"holdout_subject\":9"), std::string::npos) << log;

  // A resume keeps its held-out subject and its options.
  EXPECT_EQ(erd::testing::run_command(label + " --holdout-subject 6" + common +
                                          " --iterations 5 --resume --out " + run_dir("label"),
                                      &log),
            2);
  EXPECT_NE(log.find("was trained with --holdout-subject 9, the flags ask for 6"),
            std::string::npos)
      << log;
  EXPECT_EQ(
      erd::testing::run_command(
          label + held + " --no-context --iterations 5 --resume --out " + run_dir("label"), &log),
      2);
  EXPECT_NE(log.find("was trained with --no-context off"), std::string::npos) << log;
  // Usage errors: a held-out validation between checkpoints, an ERD option for the PF.
  EXPECT_EQ(erd::testing::run_command(erd + "video-train" + data +
                                          " --holdout-subject 9 --validate-every 1 "
                                          "--checkpoint-every 2 --out " +
                                          run_dir("x"),
                                      &log),
            2);
  EXPECT_NE(log.find("a multiple of --checkpoint-every"), std::string::npos) << log;
  EXPECT_EQ(erd::testing::run_command(
                erd + "video-train" + data + " --no-context --out " + run_dir("x"), &log),
            2);
  EXPECT_EQ(
      erd::testing::run_command(
          erd + "video-train" + data + " --validate-on tails:150 --out " + run_dir("x"), &log),
      2);
  EXPECT_NE(log.find("video-train holds out subjects, not tails"), std::string::npos) << log;
  EXPECT_EQ(erd::testing::run_command(erd + "video-train" + data +
                                          " --validate-on subject:9 --holdout-subject 9 "
                                          "--out " +
                                          run_dir("x"),
                                      &log),
            2);
  EXPECT_NE(log.find("one validation choice at a time"), std::string::npos) << log;

  // The test subject's loss when asked for, in words; the control without context.
  ASSERT_EQ(erd::testing::run_command(
                erd + "video-train --task label" + data + init + recipe +
                    " --no-context --test-clips 1 --clip-steps 3 --iterations 1 --out " +
                    run_dir("control"),
                &log),
            0)
      << log;
  EXPECT_NE(log.find("test subject 5 loss at 1"), std::string::npos) << log;
  EXPECT_NE(log.find("no temporal context"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "control/test.csv"));

  // A forecaster from the labeller's file: its architecture must be repeated.
  const std::string forecast = erd + "-q video-train --task forecast" + data +
                               " --input 64 --clip-steps 3" + " --init " + run_dir("label") +
                               "/best.safetensors --iterations 1";
  ASSERT_EQ(erd::testing::run_command(forecast + recipe + " --out " + run_dir("forecast"), &log), 0)
      << log;
  EXPECT_EQ(
      erd::testing::run_command(
          forecast + " --clips 1 --hidden 9 --decoder 8 --reduce 3 --out " + run_dir("forecast-9"),
          &log),
      2);
  EXPECT_NE(log.find("is a labeller of input 64"), std::string::npos) << log;
}

}  // namespace
}  // namespace erd
