// video-train's runs (train/video_validation.h) on the one loop, driven by a fake trainer:
// log.csv, test.csv and holdout.csv, the order of the test loss, the checkpoint and the
// held-out validation, best.safetensors, holdout.csv read back by a resumed run, and runs
// killed between a checkpoint and its validation's row (also one at the end of a run).
#include "erd/train/video_validation.h"

#include <array>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/test_util.h"

namespace erd::train {
namespace {

// Steps whose loss is 1 / iteration; a scoring's PCK is taken from kPcks by iteration.
// `events` lists the steps, scorings (of `scored`'s test or held-out clips) and files saved
// in the order they came.
class FakeRun final : public VideoRunModel {
 public:
  FakeRun(const VideoScoredClips& scored, long long at, long long iterations)
      : scored_(scored), iteration_(at), iterations_(iterations) {}
  long long iteration() const override { return iteration_; }
  long long iterations() const override { return iterations_; }
  bool done() const override { return iteration_ >= iterations_; }
  RunStep step() override {
    ++iteration_;
    events.push_back("step " + std::to_string(iteration_));
    return {iteration_, 1.0 / static_cast<double>(iteration_), 0.5, 1e-3, 0.0};
  }
  ClipScore score(const VideoClipSet& set) override {
    ++scorings;
    events.push_back((&set == &*scored_.test ? "test " : "holdout ") + std::to_string(iteration_));
    return {0.25, kPcks.at(static_cast<std::size_t>(iteration_))};
  }
  void save_checkpoint(const std::filesystem::path& path) override {
    save(path.filename().string() + "@" + std::to_string(iteration_));
  }
  void save_parameters(const std::filesystem::path& path, long long iteration,
                       const char*) override {
    save(path.filename().string() + "#" + std::to_string(iteration));
  }
  static constexpr std::array<double, 7> kPcks = {0.0, 0.1, 0.3, 0.2, 0.2, 0.5, 0.1};
  std::vector<std::string> saves, events;
  int scorings = 0;

 private:
  void save(const std::string& what) {
    saves.push_back(what);
    events.push_back(what);
  }

  const VideoScoredClips& scored_;
  long long iteration_, iterations_;
};

// log.csv without its last column (the seconds since the start).
std::string log_rows(const std::filesystem::path& path) {
  std::istringstream in(erd::testing::read_text(path));
  std::string out, line;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// Runs on held-out clips only, validated every 2 iterations and checkpointed at every one, in
// a fresh folder.
struct HeldOutOnly {
  HeldOutOnly() {
    scored.holdout.emplace();
    o.out = tmp.path();
    o.validate_every = 2;
    o.checkpoint_every = 1;
  }
  // A run from `at` to `end`; `resumed_end`: a resumed run's earlier end.
  FakeRun run(long long at, long long end, std::optional<long long> resumed_end) {
    FakeRun r(scored, at, end);
    o.resumed_end = resumed_end;
    run_video_training(r, scored, o, progress);
    return r;
  }
  // holdout.csv with its row of 2 only (a kill lost the rows after it).
  void keep_the_row_of_2() const {
    erd::testing::write_text(
        tmp.path() / "holdout.csv",
        "iteration,holdout_loss,holdout_pck_0.2\n2,0.25,0.29999999999999999\n");
  }

  erd::testing::TempDir tmp;
  VideoScoredClips scored;
  VideoRunOptions o;
  NullProgress progress;
};

TEST(VideoHoldoutLog, ReadsBackTheBestAndAppendsOnResume) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "holdout.csv";
  {
    VideoHoldoutLog log(path, false);
    EXPECT_TRUE(log.improves({9.0, 0.0}));  // the first validation always is the best
    log.record(2, {0.5, 0.25});
    log.record(4, {0.4, 0.5});
    log.record(6, {0.3, 0.375});
    EXPECT_EQ(log.best_iteration(), 4);
  }
  EXPECT_EQ(erd::testing::read_text(path),
            "iteration,holdout_loss,holdout_pck_0.2\n2,0.5,0.25\n4,0.40000000000000002,0.5\n"
            "6,0.29999999999999999,0.375\n");
  VideoHoldoutLog resumed(path, true);
  EXPECT_EQ(resumed.last_iteration(), 6);
  EXPECT_EQ(resumed.best_iteration(), 4);
  EXPECT_EQ(resumed.best().loss, 0.4);  // exactly the score computed
  EXPECT_FALSE(resumed.improves({0.1, 0.375}));
  EXPECT_TRUE(resumed.improves({0.1, 0.5}));  // a tie of PCK goes to the lower loss
  resumed.record(8, {0.2, 0.625});
  EXPECT_EQ(resumed.best_iteration(), 8);
  // A new run starts the file again.
  {
    const VideoHoldoutLog fresh(path, false);
    EXPECT_EQ(fresh.last_iteration(), -1);
  }
  EXPECT_EQ(erd::testing::read_text(path), "iteration,holdout_loss,holdout_pck_0.2\n");
}

TEST(VideoHoldoutLog, ARowThatIsNotOneIsAParseError) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "holdout.csv";
  erd::testing::write_text(path, "iteration,holdout_loss,holdout_pck_0.2\n2,0.5\n");
  try {
    VideoHoldoutLog log(path, true);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kParse);
    EXPECT_NE(std::string(e.what()).find("holdout.csv:2"), std::string::npos) << e.what();
  }
}

TEST(VideoValidation, LogsChecksValidatesAndResumesAfterAKill) {
  erd::testing::TempDir tmp;
  VideoScoredClips scored;
  scored.test.emplace();
  scored.holdout.emplace();
  scored.holdout_subject = 9;
  VideoRunOptions o;
  o.out = tmp.path();
  o.validate_every = 2;
  o.checkpoint_every = 2;
  std::ostringstream console;
  o.console = &console;
  NullProgress progress;
  FakeRun run(scored, 0, 3);
  run_video_training(run, scored, o, progress);
  EXPECT_EQ(log_rows(tmp.path() / "log.csv"),
            "iteration,loss,grad_norm,lr\n1,1,0.5,0.001\n2,0.5,0.5,0.001\n3,0.333333,0.5,0.001\n");
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "test.csv"),
            "iteration,test_loss\n2,0.25\n3,0.25\n");
  // Validations at 2 and at the end; the best is written before its row, after the checkpoint.
  EXPECT_EQ(run.saves, (std::vector<std::string>{"checkpoint.safetensors@2", "best.safetensors#2",
                                                 "checkpoint.safetensors@3"}));
  // The test loss before the checkpoint of its iteration, the held-out validation after it.
  EXPECT_EQ(run.events,
            (std::vector<std::string>{"step 1", "step 2", "test 2", "checkpoint.safetensors@2",
                                      "holdout 2", "best.safetensors#2", "step 3", "test 3",
                                      "checkpoint.safetensors@3", "holdout 3"}));
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "holdout.csv"),
            "iteration,holdout_loss,holdout_pck_0.2\n2,0.25,0.29999999999999999\n"
            "3,0.25,0.20000000000000001\n");
  EXPECT_NE(console.str().find("held-out subject 9 at 2: loss 0.25, PCK@0.2 30.00 %; best 30.00 % "
                               "at 2\n"),
            std::string::npos)
      << console.str();

  // Killed after the checkpoint of 2: rows past it were logged, one cut, and holdout.csv
  // lost the row of 2 (the kill came before it). The resumed run trims the logs, validates 2
  // again and goes on to 5.
  erd::testing::write_text(tmp.path() / "holdout.csv", "iteration,holdout_loss,holdout_pck_0.2\n");
  erd::testing::write_text(tmp.path() / "test.csv", "iteration,test_loss\n2,0.25\n3,0.25\n4,0.");
  FakeRun resumed(scored, 2, 5);
  o.resumed_end = 3;
  o.console = nullptr;
  run_video_training(resumed, scored, o, progress);
  EXPECT_EQ(log_rows(tmp.path() / "log.csv"),
            "iteration,loss,grad_norm,lr\n1,1,0.5,0.001\n2,0.5,0.5,0.001\n3,0.333333,0.5,0.001\n"
            "4,0.25,0.5,0.001\n5,0.2,0.5,0.001\n");
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "test.csv"),
            "iteration,test_loss\n2,0.25\n4,0.25\n5,0.25\n");
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "holdout.csv"),
            "iteration,holdout_loss,holdout_pck_0.2\n2,0.25,0.29999999999999999\n"
            "4,0.25,0.20000000000000001\n5,0.25,0.5\n");
  EXPECT_EQ(resumed.saves,
            (std::vector<std::string>{"best.safetensors#2", "checkpoint.safetensors@4",
                                      "checkpoint.safetensors@5", "best.safetensors#5"}));
  EXPECT_EQ(resumed.scorings, 5);  // 2 again, then 4 and 5 for both sets
  EXPECT_EQ(std::vector<std::string>(resumed.events.begin(), resumed.events.begin() + 3),
            (std::vector<std::string>{"holdout 2", "best.safetensors#2", "step 3"}));
}

TEST(VideoValidation, AResumedRunAtItsValidatedCheckpointDoesNotValidateAgain) {
  HeldOutOnly h;
  h.run(0, 2, std::nullopt);
  EXPECT_FALSE(std::filesystem::exists(h.tmp.path() / "test.csv"));
  const FakeRun resumed = h.run(2, 3, 2);
  EXPECT_EQ(resumed.scorings, 1);  // only the end, 3
  EXPECT_EQ(erd::testing::read_text(h.tmp.path() / "holdout.csv"),
            "iteration,holdout_loss,holdout_pck_0.2\n2,0.25,0.29999999999999999\n"
            "3,0.25,0.20000000000000001\n");
}

// Asked for 3 iterations (validated at 2 and at its end, 3), killed before the row of 3: the
// run resumed to 5 validates 3 again before its first step, though 3 is no multiple of 2.
TEST(VideoValidation, AResumedRunWhoseEndWasAValidationPointValidatesItAgain) {
  HeldOutOnly h;
  h.run(0, 3, std::nullopt);
  h.keep_the_row_of_2();
  const FakeRun resumed = h.run(3, 5, 3);
  EXPECT_EQ(resumed.events,
            (std::vector<std::string>{"holdout 3", "step 4", "checkpoint.safetensors@4",
                                      "holdout 4", "step 5", "checkpoint.safetensors@5",
                                      "holdout 5", "best.safetensors#5"}));
  EXPECT_EQ(erd::testing::read_text(h.tmp.path() / "holdout.csv"),
            "iteration,holdout_loss,holdout_pck_0.2\n2,0.25,0.29999999999999999\n"
            "3,0.25,0.20000000000000001\n4,0.25,0.20000000000000001\n5,0.25,0.5\n");
  // Had it been asked for 4 before, 3 was no validation point: nothing to redo.
  h.keep_the_row_of_2();
  const FakeRun again = h.run(3, 4, 4);
  EXPECT_EQ(again.events,
            (std::vector<std::string>{"step 4", "checkpoint.safetensors@4", "holdout 4"}));
}

}  // namespace
}  // namespace erd::train
