// End-to-end tests of the video commands on the real mocap: render crops, train a tiny
// per-frame detector for a few steps and resume it, and score it with PCK, VITERBI and the
// Oracle.
#include <gtest/gtest.h>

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
  ASSERT_EQ(erd::testing::run_command(erd + "video-render" + data + " --count 3 --size 64 --maps --out " +
                                          png.string(),
                                      &log),
            0)
      << log;
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  const std::string run = (tmp.path() / "pf").string();
  const std::string train = erd + "-q video-train" + data +
                            " --actions walking --input 48 --batch 2 --checkpoint-every 2 --out " + run;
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
  ASSERT_EQ(erd::testing::run_command(erd + "-q video-eval --task forecast" + data + " --model " + run +
                                          "/checkpoint.safetensors --actions walking --clip 5 "
                                          "--clip-every 1000",
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("| NM | all |"), std::string::npos) << log;
  EXPECT_NE(log.find("| CV-exact | knees |"), std::string::npos) << log;
}

}  // namespace
}  // namespace erd
