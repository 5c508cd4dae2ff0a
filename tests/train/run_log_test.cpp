// The run folder's logs (train/run_log.h): trimming a killed run's rows past its checkpoint,
// opening a log fresh or for a resumed run, and holdout.csv's scores read back exactly.
#include "erd/train/run_log.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

TEST(RunLog, TrimKeepsTheHeaderAndTheCompleteRowsUpToTheCheckpoint) {
  erd::testing::TempDir tmp;
  const auto log = tmp.path() / "log.csv";
  erd::testing::write_text(log, "iteration,loss\n1,0.5\n2,0.4\n3,0.3\n4,0.2\n5,0.");
  trim_log(log, 3);
  EXPECT_EQ(erd::testing::read_text(log), "iteration,loss\n1,0.5\n2,0.4\n3,0.3\n");
  // A row cut by the kill goes even when it is before the checkpoint, and so does a stray
  // line that is not a row.
  erd::testing::write_text(log, "iteration,loss\n1,0.5\nsomething\n2,0.");
  trim_log(log, 10);
  EXPECT_EQ(erd::testing::read_text(log), "iteration,loss\n1,0.5\n");
  trim_log(tmp.path() / "missing.csv", 3);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "missing.csv"));
}

TEST(RunLog, OpensANewLogWithItsHeaderAndAResumedOneAfterItsCheckpoint) {
  erd::testing::TempDir tmp;
  const auto out = tmp.path() / "run";
  open_run_log(out, "log.csv", false, 0, "iteration,loss") << "1,0.5\n2,0.4\n3,0.3\n";
  open_run_log(out, "log.csv", true, 2, "iteration,loss") << "3,0.25\n";
  EXPECT_EQ(erd::testing::read_text(out / "log.csv"), "iteration,loss\n1,0.5\n2,0.4\n3,0.25\n");
  // A resumed run without the file (a new --validate-on, say) starts it.
  open_run_log(out, "test.csv", true, 2, "iteration,action") << "3,walking\n";
  EXPECT_EQ(erd::testing::read_text(out / "test.csv"), "iteration,action\n3,walking\n");
}

HoldoutLog::Validation validation(double walking, double eating) {
  return HoldoutLog::measure({{"walking", std::vector<double>(6, walking)},
                              {"eating", {eating, eating, eating, eating, eating, eating}}});
}

// Each action counts once; a tie keeps the earlier best; a resumed run reads back the scores
// of the rows up to its checkpoint to the last bit (17 digits) and forgets the later ones.
TEST(RunLog, HoldoutScoresTiesAndResumesExactly) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "holdout.csv";
  const double third = 1.0 / 3.0;
  {
    HoldoutLog log(path, std::nullopt, 0, true);
    EXPECT_DOUBLE_EQ(validation(1.0, 2.0).score, 1.5);
    log.record(2, validation(third, 1.0));
    EXPECT_FALSE(log.improves(validation(third, 1.0).score));
    log.record(4, validation(third, 1.0));
    log.record(6, validation(0.1, 0.1));
    EXPECT_EQ(log.best_iteration(), 6);
  }
  HoldoutLog resumed(path, 4, 2, false);
  EXPECT_EQ(resumed.last_iteration(), 4);
  EXPECT_EQ(resumed.best_iteration(), 2);
  EXPECT_EQ(resumed.best_score(), validation(third, 1.0).score);
  EXPECT_TRUE(resumed.stop());  // patience 2: 4 - 2 >= 2
  EXPECT_THROW(HoldoutLog::measure({}), Error);
  EXPECT_THROW(HoldoutLog::measure({{"walking", {1.0, 2.0}}}), Error);
}

// The writer of a resumed run cuts the rows after its checkpoint (and a half-written one), so
// that the iterations validated again are logged once.
TEST(RunLog, AResumedHoldoutLogCutsTheRowsAfterItsCheckpoint) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "holdout.csv";
  {
    HoldoutLog log(path, std::nullopt, 0, true);
    log.record(2, validation(1.0, 1.0));
    log.record(4, validation(0.5, 0.5));
  }
  const std::string two = erd::testing::read_text(path);
  erd::testing::write_text(path, two + "6,walking,1,1,1,1,1,1\n6,eating,1,1,1,1,1,1\n8,walk");
  {
    HoldoutLog resumed(path, 4, 0, true);
    EXPECT_EQ(erd::testing::read_text(path), two);
    resumed.record(6, validation(0.25, 0.25));
    EXPECT_EQ(resumed.best_iteration(), 6);
  }
  HoldoutLog again(path, 6, 0, false);
  EXPECT_EQ(again.best_iteration(), 6);
  EXPECT_EQ(again.best_score(), 0.25);
}

TEST(RunLog, AHoldoutRowOfAnotherShapeIsAParseErrorNamingTheFile) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "holdout.csv";
  erd::testing::write_text(path, "iteration,action,80,160,320,400,560,1000\n2,walking,1,2\n");
  try {
    HoldoutLog(path, 2, 0, false);
    ADD_FAILURE() << "accepted a short row";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kParse);
    EXPECT_NE(std::string(e.what()).find(path.string() + ":2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace erd::train
