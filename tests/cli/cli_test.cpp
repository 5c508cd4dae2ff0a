// End-to-end tests of the `erd` binary: exit codes, stdout and stderr on small fixtures
// made here, and on the real data set when it is present.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "erd/io/image.h"

#include "tests/test_util.h"

namespace erd {
namespace {

using testing::CliRun;
CliRun run(const std::string& args) { return testing::run_erd(args); }

using TinyData = testing::TinyWalkingData;

TEST(Cli, HelpListsTheSubcommandsAndExitsZero) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("eval"), std::string::npos);
  EXPECT_NE(r.out.find("info"), std::string::npos);
  const CliRun e = run("eval --help");
  EXPECT_EQ(e.code, 0);
  EXPECT_NE(e.out.find("80,160,320,400,560,1000"), std::string::npos) << "defaults shown";
}

TEST(Cli, EvalPrintsOneCsvRowPerModelAndAction) {
  TinyData data;
  const CliRun r = run("eval " + data.flag() +
                       " --model zero-velocity,constant-velocity --actions walking,eating "
                       "--format csv --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "model,action,status,80,160,320,400,560,1000");
  EXPECT_NE(r.out.find("\nzero-velocity,walking,ok,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nzero-velocity,eating,missing S5/eating_1 S5/eating_2,,,,,,\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\nconstant-velocity,walking,ok,"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << "--quiet: " << r.err;
}

// Noise on the frames fed back applies to the networks that feed theirs back; a baseline in
// the same list runs without it, and its results say so.
TEST(Cli, EvalNotesTheModelsThatFeedbackNoiseDoesNotReach) {
  TinyData data;
  const CliRun r = run("eval " + data.flag() +
                       " --model zero-velocity --actions walking --feedback-noise 0.1 --format md");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("zero-velocity does not feed its own frames back: scored without "
                       "--feedback-noise"),
            std::string::npos)
      << r.out;
}

// A video network given where a motion model is expected is named as such, not misread.
TEST(Cli, AVideoModelIsRefusedAsAMotionModelWithWhatItIs) {
  TinyData data;
  const CliRun r = run("eval " + data.flag() + " --model " + ERD_SOURCE_DIR +
                       "/models/pf-v2.safetensors --actions walking");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is a video model (pose-cnn"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("erd video-eval"), std::string::npos) << r.err;
}

TEST(Cli, EvalWithAllHorizonsHasOneColumnPerFutureFrame) {
  TinyData data;
  const CliRun r = run("eval " + data.flag() +
                       " --model zero-velocity --actions walking --horizons all --format csv -q");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 3 + 99);
  EXPECT_NE(header.find(",40,80,"), std::string::npos);
  EXPECT_NE(header.find(",4000"), std::string::npos);
}

TEST(Cli, EvalWritesResultFilesWithProvenance) {
  TinyData data;
  erd::testing::TempDir out;
  const CliRun r =
      run("eval " + data.flag() + " --model zero-velocity --actions walking -q --results " +
          out.path().string() + " --name t");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* ext : {"md", "csv", "json"}) {
    std::ifstream f(out.path() / (std::string("t.") + ext));
    std::string text((std::istreambuf_iterator<char>(f)), {});
    EXPECT_NE(text.find("command: erd eval"), std::string::npos) << ext;
  }
  EXPECT_NE(r.out.find("| walking | published | 0.39 |"), std::string::npos) << r.out;
}

TEST(Cli, EvalUnderSeveralProtocolsAndMetricsSummarisesThemAll) {
  TinyData data;
  const CliRun r = run("eval " + data.flag() +
                       " --model zero-velocity --actions walking --protocol srnn8,w256,all "
                       "--stride 5 --metric euler,mpjpe --format csv -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "protocol,stride,metric,model,action,status,80,160,320,400,560,1000");
  for (const char* p : {"srnn8,5,euler,", "srnn8,5,mpjpe,", "w256,5,euler,", "w256,5,mpjpe,",
                        "all,5,euler,", "all,5,mpjpe,"}) {
    EXPECT_NE(r.out.find(std::string("\n") + p + "zero-velocity,walking,ok,"), std::string::npos)
        << p << "\n"
        << r.out;
  }
  const CliRun md =
      run("eval " + data.flag() + " --model zero-velocity --actions walking --protocol w256 -q");
  ASSERT_EQ(md.code, 0) << md.err;
  EXPECT_NE(md.out.find("256 windows per action"), std::string::npos) << md.out;
  EXPECT_EQ(md.out.find("| walking | published | 0.39 |"), std::string::npos)
      << "the 8-window published numbers are not printed beside 256-window results";
  const CliRun bad = run("eval --protocol w128");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("protocol \"w128\""), std::string::npos) << bad.err;
}

TEST(Cli, EvalPerJointSplitsTheErrorOverTheJoints) {
  TinyData data;
  const std::string base =
      "eval " + data.flag() + " --model zero-velocity --actions walking --horizons 80 -q";
  const CliRun r = run(base + " --per-joint --format csv");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "model,action,joint,horizon_ms,rms,share");
  double shares = 0.0, all_rms = -1.0;
  int joints = 0;
  while (std::getline(lines, line)) {
    const auto last = line.rfind(','), before = line.rfind(',', last - 1);
    const double rms = std::stod(line.substr(before + 1, last - before - 1));
    if (line.find(",all joints,") != std::string::npos) {
      all_rms = rms;
    } else {
      shares += std::stod(line.substr(last + 1));
      ++joints;
    }
  }
  EXPECT_GT(joints, 0) << r.out;
  EXPECT_NEAR(shares, 1.0, 1e-9) << r.out;
  // The RMS over the windows is at least their mean, the number of the action table.
  const CliRun table = run(base + " --format csv");
  ASSERT_EQ(table.code, 0) << table.err;
  const double mean = std::stod(table.out.substr(table.out.rfind(',') + 1));
  EXPECT_GE(all_rms, mean - 1e-12) << r.out << table.out;
  EXPECT_LT(all_rms, 2.0 * mean) << r.out << table.out;
  const CliRun md = run(base + " --per-joint");
  EXPECT_NE(md.out.find("## zero-velocity, walking: per joint"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("| RightLeg |"), std::string::npos) << md.out;
  const CliRun mpjpe = run(base + " --per-joint --metric mpjpe");
  EXPECT_EQ(mpjpe.code, 2);
  EXPECT_NE(mpjpe.err.find("--per-joint splits the Euler error"), std::string::npos) << mpjpe.err;
}

TEST(Cli, UsageErrorsExitTwoWithAClearMessage) {
  const CliRun bad_model = run("eval --model nope");
  EXPECT_EQ(bad_model.code, 2);
  EXPECT_NE(bad_model.err.find("erd: error: unknown model \"nope\""), std::string::npos)
      << bad_model.err;
  const CliRun bad_horizon = run("eval --horizons 81");
  EXPECT_EQ(bad_horizon.code, 2);
  EXPECT_NE(bad_horizon.err.find("horizon 81 ms"), std::string::npos) << bad_horizon.err;
  const CliRun bad_flag = run("eval --no-such-flag");
  EXPECT_EQ(bad_flag.code, 2);
  EXPECT_EQ(run("").code, 2);
}

TEST(Cli, MissingDataDirectoryExitsOneAndSaysWhereItLooked) {
  const CliRun r = run("eval --data /nonexistent/h36m -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/h36m"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ERD_DATA"), std::string::npos) << r.err;
}

TEST(Cli, BadDataFileExitsOneNamingFileAndLine) {
  TinyData data;
  erd::testing::write_text(data.dir.path() / "S5/walking_2.txt", "0.1,0.2\n");
  const CliRun r = run("eval " + data.flag() + " --model zero-velocity --actions walking -q");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("walking_2.txt:1: expected 99 comma-separated values, got 2"),
            std::string::npos)
      << r.err;
}

TEST(Cli, InfoOnTheRealDataListsTheMissingFiles) {
  ERD_REQUIRE_DATA(dir);
  const CliRun r = run("info -q --data " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("missing files (21)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| all | 189 | 210 | 429921 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("walking: windows 1087 955 1145 332 660 304 201 54"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("54 used dims"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("subject-5 test file: S6/posing_1 S6/posing_2 S8/smoking_1 S8/smoking_2 "
                       "S11/sittingdown_2"),
            std::string::npos)
      << r.out;
}

TEST(Cli, PlotDrawsResultsAndTrainingLogs) {
  erd::testing::TempDir tmp;
  const auto results = tmp.path() / "r.csv", log = tmp.path() / "run" / "log.csv";
  erd::testing::write_text(
      results,
      "# command: erd eval\nmodel,action,status,80,160\n"
      "zero-velocity,walking,ok,0.39,0.68\nzero-velocity,eating,ok,0.27,0.48\n");
  erd::testing::write_text(log, "iteration,loss,grad_norm\n1,100,5\n2,50,4\n3,20,3\n");
  const auto png = (tmp.path() / "r.png").string(), svg = (tmp.path() / "l.svg").string();
  CliRun r =
      run("-q plot --results " + results.string() +
          " --action eating --published zero-velocity --width 640 --height 360 --out " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Image img = io::read_png(png);
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), 360);
  r = run("-q plot --log " + log.string() + " --out " + svg);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<polyline"), std::string::npos);
  EXPECT_NE(text.find(">run</text>"), std::string::npos);  // the series is named by its run folder
  r = run("-q plot --log " + log.string() + " --column speed --out " + svg);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no column \"speed\" (columns: iteration, loss, grad_norm)"),
            std::string::npos)
      << r.err;
  r = run("-q plot --results " + results.string() + " --out x.gif");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected a .svg or .png file"), std::string::npos) << r.err;
}

// An animation may be a minute long; a PNG sheet of that many tiles is refused by name.
TEST(Cli, RenderPlaysLongMotionAsAnAnimationButRefusesItAsASheet) {
  erd::testing::TempDir tmp;
  const auto motion = tmp.path() / "still.txt";
  {
    std::ofstream out(motion);
    for (int t = 0; t < 300; ++t) {
      for (int k = 0; k < 99; ++k) out << (k ? ",0" : "0");
      out << "\n";
    }
  }
  const std::string common =
      "-q render --motion " + motion.string() + " --fps 25 --every 1 --count 150 --size 40";
  CliRun r = run(common + " --out " + (tmp.path() / "a.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--count 150: a PNG sheet holds at most 100"), std::string::npos) << r.err;
  r = run(common + " --out " + (tmp.path() / "a.gif").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(tmp.path() / "a.gif"), 0u);
}

TEST(Cli, RenderDrawsTheTruthAndEachModelOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto png = (tmp.path() / "f.png").string();
  // The Figure 2 layout: a row for the truth, then one per model, tiles of 60 x 75 pixels.
  CliRun r = run("-q render --data " + dir.string() +
                 " --model zero-velocity,constant-velocity --action walking --window 1 --every 5"
                 " --count 4 --size 60 --out " +
                 png);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::Image img = io::read_png(png);
  EXPECT_EQ(img.width(), 4 * 60);
  EXPECT_EQ(img.height(), 3 * 75);
  // Each row is labelled in its top-left corner (dark text on the light background).
  for (int row = 0; row < 3; ++row) {
    bool dark = false;
    for (Index y = row * 75 + 6; y < row * 75 + 20; ++y)
      for (Index x = 6; x < 40; ++x) dark |= img.at(x, y) == io::Rgb{60, 60, 60};
    EXPECT_TRUE(dark) << "row " << row;
  }
  // --overlay draws the truth in grey into the model rows; with the root trajectory a
  // zero-velocity walker keeps moving, so its tiles differ between fixed and treadmill.
  const auto fixed = (tmp.path() / "fixed.png").string(), tread = (tmp.path() / "t.png").string();
  const std::string common =
      "-q render --data " + dir.string() +
      " --model zero-velocity --action walking --every 5 --count 6 --size 60";
  ASSERT_EQ(run(common + " --overlay --camera fixed --out " + fixed).code, 0);
  ASSERT_EQ(run(common + " --overlay --out " + tread).code, 0);
  ASSERT_EQ(run(common + " --overlay --camera follow --out " + png).code, 0);
  const io::Image a = io::read_png(fixed), b = io::read_png(tread);
  int grey = 0;
  for (Index y = 75; y < 150; ++y)
    for (Index x = 0; x < a.width(); ++x)
      grey += a.at(x, y).r == a.at(x, y).g && a.at(x, y).r < 190 && a.at(x, y).r > 100;
  EXPECT_GT(grey, 50) << "the ground-truth ghost is drawn in the model row";
  EXPECT_NE(a.pixels(), b.pixels());
  r = run("-q render --data " + dir.string() + " --motion x.txt --overlay --out " + png);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("needs --model"), std::string::npos) << r.err;
  // predict takes the same names: a baseline continues a test window.
  r = run("-q predict --data " + dir.string() +
          " --model zero-velocity --action walking --frames 3 --out -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
}

TEST(Cli, AModelFileAskingForMoreParametersThanItHoldsIsRefusedBeforeAllocatingOnRealData) {
  ERD_REQUIRE_DATA(dir);  // eval finds the data set before it loads models
  // erd.config asks for an LSTM of 10^7 units (4e14 parameters); the file holds 4 floats.
  const std::string file =
      std::string(ERD_SOURCE_DIR) + "/tests/fixtures/fuzz/model_huge_config.safetensors";
  const CliRun r = run("eval -q --actions walking --data " + dir.string() + " --model " + file);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("the configuration has 400002770000054 parameters, more than the 4 values"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace erd
