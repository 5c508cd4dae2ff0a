// The network run loop (train/run_loop.h) and its validations (train/run_validation.h),
// driven by a fake model whose steps are instant and whose held-out scores the test chooses:
// the checkpoint and snapshot cadence, log.csv's rows, early stopping on patience with the
// tie rule of best.safetensors, a resumed run that continues at its checkpoint, the
// reported-only validations, the console's lines, and the order in which the loop calls a
// validator (a fake one here; the video's is tested in video_validation_test.cpp).
#include "erd/train/run_loop.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace erd::train {
namespace {

namespace fs = std::filesystem;

// A model that steps instantly; each validation scores one action ("walking") with the
// score of the present iteration (`scores`, 10 where none is given) at all six horizons.
class FakeRun final : public NetworkRunModel {
 public:
  FakeRun(long long iterations, long long start = 0) : end_(iterations), iteration_(start) {}

  long long iteration() const override { return iteration_; }
  bool done() const override { return iteration_ >= end_; }
  RunStep step() override {
    ++iteration_;
    return {iteration_, 100.0 + static_cast<double>(iteration_), 2.5, 0.001, 0.25};
  }
  void save_checkpoint(const fs::path& path) override {
    checkpoints.push_back(iteration_);
    erd::testing::write_text(path, std::to_string(iteration_));
  }
  void save_parameters(const fs::path& path, long long iteration, const char* selected) override {
    saved.push_back({path.filename().string(), iteration, selected});
    erd::testing::write_text(path, std::to_string(iteration));
  }
  std::vector<ActionErrors> validate() override {
    validations.push_back(iteration_);
    const auto s = scores.find(iteration_);
    const double score = s == scores.end() ? 10.0 : s->second;
    return {{"walking", std::vector<double>(6, score)}};
  }

  struct Saved {
    std::string file;
    long long iteration;
    std::string selected;
  };
  std::map<long long, double> scores;
  std::vector<long long> checkpoints, validations;
  std::vector<Saved> saved;

 private:
  long long end_, iteration_;
};

// The first cell of every row of a CSV file (its header left out).
std::vector<long long> first_cells(const fs::path& csv) {
  std::istringstream in(erd::testing::read_text(csv));
  std::string line;
  std::getline(in, line);
  std::vector<long long> out;
  while (std::getline(in, line)) out.push_back(std::stoll(line.substr(0, line.find(','))));
  return out;
}

// The "iter N/T" of each progress line in `text`.
std::vector<std::string> iter_lines(const std::string& text) {
  std::vector<std::string> iters;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("iter ", 0) == 0) iters.push_back(line.substr(0, line.find("  ")));
  return iters;
}

RunOptions options(const fs::path& out, long long iterations, long long checkpoint_every) {
  RunOptions o;
  o.out = out;
  o.iterations = iterations;
  o.checkpoint_every = checkpoint_every;
  return o;
}

RunOptions held_out_options(const fs::path& out, long long iterations, long long every) {
  RunOptions o = options(out, iterations, every);
  o.validation.use = ValidationUse::kSelect;
  o.validation.every = every;
  o.validation.label = "held-out subject 9";
  return o;
}

TEST(RunLoop, ChecksPointsEveryNIterationsAndAtTheEndAndKeepsSnapshots) {
  erd::testing::TempDir tmp;
  FakeRun model(7);
  RunOptions o = options(tmp.path() / "run", 7, 3);
  o.keep_every = 2;
  NullProgress progress;
  run_training(model, o, progress);
  EXPECT_EQ(model.checkpoints, (std::vector<long long>{3, 6, 7}));
  ASSERT_EQ(model.saved.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const long long i = 2 * static_cast<long long>(k + 1);
    EXPECT_EQ(model.saved[k].file, "snapshot-" + std::to_string(i) + ".safetensors");
    EXPECT_EQ(model.saved[k].iteration, i);
    EXPECT_EQ(model.saved[k].selected, kIterationSelected);
  }
  EXPECT_TRUE(model.validations.empty());
  const std::string log = erd::testing::read_text(o.out / "log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')), "iteration,loss,grad_norm,lr,seconds");
  EXPECT_EQ(log.find("\n1,101,2.5,0.001,"), log.find('\n')) << log;
  EXPECT_EQ(first_cells(o.out / "log.csv"), (std::vector<long long>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_FALSE(fs::exists(o.out / "holdout.csv"));
}

TEST(RunLoop, LogsTheNoiseColumnWhenAsked) {
  erd::testing::TempDir tmp;
  FakeRun model(2);
  RunOptions o = options(tmp.path(), 2, 250);
  o.log_noise = true;
  NullProgress progress;
  run_training(model, o, progress);
  const std::string log = erd::testing::read_text(o.out / "log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')), "iteration,loss,grad_norm,lr,noise,seconds");
  EXPECT_NE(log.find("\n2,102,2.5,0.001,0.25,"), std::string::npos) << log;
}

// Scores 5, 4, 4, 4.5 at 2, 4, 6, 8: the tie at 6 keeps the best at 4, so best.safetensors
// is written at 2 and 4 only, and patience 4 stops the run after the validation at 8.
TEST(RunLoop, PatienceStopsAfterNIterationsWithoutALowerScoreAndTiesKeepTheEarlierBest) {
  erd::testing::TempDir tmp;
  FakeRun model(40);
  model.scores = {{2, 5.0}, {4, 4.0}, {6, 4.0}, {8, 4.5}};
  RunOptions o = held_out_options(tmp.path(), 40, 2);
  o.validation.patience = 4;
  std::ostringstream console;
  o.console = &console;
  NullProgress progress;
  run_training(model, o, progress);
  EXPECT_EQ(model.iteration(), 8);
  EXPECT_EQ(model.validations, (std::vector<long long>{2, 4, 6, 8}));
  ASSERT_EQ(model.saved.size(), 2u);
  EXPECT_EQ(model.saved[0].iteration, 2);
  EXPECT_EQ(model.saved[1].iteration, 4);
  EXPECT_EQ(model.saved[1].file, "best.safetensors");
  EXPECT_EQ(model.saved[1].selected, kBestSelected);
  EXPECT_EQ(erd::testing::read_text(tmp.path() / "best.safetensors"), "4");
  EXPECT_EQ(first_cells(tmp.path() / "holdout.csv"), (std::vector<long long>{2, 4, 6, 8}));
  const std::string text = console.str();
  EXPECT_NE(text.find("held-out subject 9 at 6: score 4.0000; best 4.0000 at 4\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("train: stopped at iteration 8, 4 iterations after the lowest held-out "
                      "error (iteration 4; --patience 4); " +
                      (tmp.path() / "best.safetensors").string() + "\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("train: done; " + (tmp.path() / "checkpoint.safetensors").string()),
            std::string::npos);
}

TEST(RunLoop, WithoutPatienceTrainsEveryIteration) {
  erd::testing::TempDir tmp;
  FakeRun model(12);
  model.scores = {{4, 1.0}};
  NullProgress progress;
  run_training(model, held_out_options(tmp.path(), 12, 4), progress);
  EXPECT_EQ(model.iteration(), 12);
  EXPECT_EQ(model.validations, (std::vector<long long>{4, 8, 12}));
}

// A run killed after iteration 8 had logged rows past its checkpoint at 6 (one cut by the
// kill): the resumed run trims them, logs 7 .. 10 once, validates at 8 and 10 again, and
// keeps the best of the first run unless it does better.
TEST(RunLoop, AResumedRunContinuesAtItsCheckpointAndTrimsTheRowsPastIt) {
  erd::testing::TempDir tmp;
  {
    FakeRun first(6);
    first.scores = {{2, 3.0}, {4, 2.0}, {6, 2.5}};
    NullProgress progress;
    run_training(first, held_out_options(tmp.path(), 6, 2), progress);
  }
  // holdout.csv has no row past the checkpoint: a validation follows its checkpoint.
  std::ofstream(tmp.path() / "log.csv", std::ios::app) << "7,1,1,1,1\n8,1,1,1,1\n9,0.5";
  FakeRun resumed(10, 6);
  resumed.scores = {{8, 2.2}, {10, 1.5}};
  RunOptions o = held_out_options(tmp.path(), 10, 2);
  o.resumed = true;
  NullProgress progress;
  run_training(resumed, o, progress);
  EXPECT_EQ(first_cells(tmp.path() / "log.csv"),
            (std::vector<long long>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(first_cells(tmp.path() / "holdout.csv"), (std::vector<long long>{2, 4, 6, 8, 10}));
  EXPECT_EQ(resumed.validations, (std::vector<long long>{8, 10}));
  EXPECT_EQ(resumed.checkpoints, (std::vector<long long>{8, 10}));
  // 2.2 at 8 is worse than the first run's 2.0 at 4, which holdout.csv remembers.
  ASSERT_EQ(resumed.saved.size(), 1u);
  EXPECT_EQ(resumed.saved[0].iteration, 10);
}

// Killed between the checkpoint at 4 and its holdout.csv rows: the resumed run validates
// iteration 4 before its first step, so that the log and best.safetensors agree.
TEST(RunLoop, AResumedRunRedoesTheValidationItsCheckpointDidNotLog) {
  erd::testing::TempDir tmp;
  {
    FakeRun first(2);
    NullProgress progress;
    run_training(first, held_out_options(tmp.path(), 2, 2), progress);
  }
  FakeRun resumed(6, 4);
  RunOptions o = held_out_options(tmp.path(), 6, 2);
  o.resumed = true;
  NullProgress progress;
  run_training(resumed, o, progress);
  EXPECT_EQ(resumed.validations, (std::vector<long long>{4, 6}));
  EXPECT_EQ(first_cells(tmp.path() / "holdout.csv"), (std::vector<long long>{2, 4, 6}));
}

// The test subject's validations go to their own log at every `every` iterations and at the
// end; they never keep a model nor stop a run.
TEST(RunLoop, ReportedValidationsAreLoggedAndNeverSelectNorStop) {
  erd::testing::TempDir tmp;
  class Report final : public NetworkRunModel {
   public:
    long long iteration() const override { return it; }
    bool done() const override { return it >= 12; }
    RunStep step() override { return {++it, 1.0, 1.0, 1.0, 0.0}; }
    void save_checkpoint(const fs::path&) override {}
    void save_parameters(const fs::path&, long long, const char*) override { ++saves; }
    std::vector<ActionErrors> validate() override {
      return {{"walking", {1, 2, 3, 4, 5, 6}}, {"eating", {2, 3, 4, 5, 6, 7}}};
    }
    long long it = 0;
    int saves = 0;
  } model;
  RunOptions o = options(tmp.path(), 12, 250);
  o.validation = {ValidationUse::kReport, 5, "test subject 5", "test.csv", 1};
  std::ostringstream console;
  o.console = &console;
  NullProgress progress;
  run_training(model, o, progress);
  EXPECT_EQ(model.it, 12);
  EXPECT_EQ(model.saves, 0);
  EXPECT_FALSE(fs::exists(tmp.path() / "holdout.csv"));
  EXPECT_EQ(first_cells(tmp.path() / "test.csv"), (std::vector<long long>{5, 5, 10, 10, 12, 12}));
  const std::string csv = erd::testing::read_text(tmp.path() / "test.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "iteration,action,80,160,320,400,560,1000");
  EXPECT_NE(csv.find("\n5,eating,2,3,4,5,6,7\n"), std::string::npos) << csv;
  EXPECT_NE(console.str().find("test subject 5 at 10 (80/160/400 ms, reported only): walking "
                               "1.00/2.00/4.00 eating 2.00/3.00/5.00\n"),
            std::string::npos)
      << console.str();
}

// Off a terminal the ERD family's line comes every 10 iterations and at the last; the MLP's
// every 500, beside the progress sink's phase.
TEST(RunLoop, PrintsTheProgressLinesOfEachStyle) {
  erd::testing::TempDir tmp;
  FakeRun lines_model(25);
  RunOptions o = options(tmp.path() / "lines", 25, 100);
  std::ostringstream lines;
  o.console = &lines;
  NullProgress none;
  run_training(lines_model, o, none);
  EXPECT_EQ(iter_lines(lines.str()),
            (std::vector<std::string>{"iter 10/25", "iter 20/25", "iter 25/25"}));
  EXPECT_NE(lines.str().find("iter 10/25  loss 110  |g| 2.5  lr 0.001  noise 0.25  "),
            std::string::npos)
      << lines.str();
  EXPECT_NE(lines.str().find(" ETA "), std::string::npos);

  class Sink final : public ProgressSink {
   public:
    void begin(std::string_view what, Index total) override {
      calls += std::string(what) + " " + std::to_string(total) + ";";
    }
    void advance(Index done) override { last = done; }
    void end() override { calls += "end;"; }
    std::string calls;
    Index last = 0;
  } sink;
  FakeRun bar_model(1000);
  o.out = tmp.path() / "bar";
  o.iterations = 1000;
  o.progress = ProgressStyle::kBar;
  std::ostringstream bar;
  o.console = &bar;
  run_training(bar_model, o, sink);
  EXPECT_EQ(sink.calls, "iterations 1000;end;");
  EXPECT_EQ(sink.last, 1000);
  const std::string text = bar.str();
  EXPECT_EQ(text.find("iter 500/1000  loss 600  |g| 2.5  lr 0.001  "), 0u) << text;
  EXPECT_NE(text.find("\niter 1000/1000  "), std::string::npos) << text;
  EXPECT_EQ(text.find("noise"), std::string::npos) << text;
}

// A model and a validator that write what the loop asks of them, in order, into one list.
class Events final : public RunValidator {
 public:
  class Model final : public RunModel {
   public:
    Model(std::vector<std::string>& events, long long end, long long start)
        : events_(events), end_(end), iteration_(start) {}
    long long iteration() const override { return iteration_; }
    bool done() const override { return iteration_ >= end_; }
    RunStep step() override {
      events_.push_back("step " + std::to_string(++iteration_));
      return {iteration_, 1.0, 1.0, 1.0, 0.0};
    }
    void save_checkpoint(const fs::path&) override {
      events_.push_back("checkpoint " + std::to_string(iteration_));
    }
    void save_parameters(const fs::path& path, long long iteration, const char*) override {
      events_.push_back(path.filename().string() + " " + std::to_string(iteration));
    }

   private:
    std::vector<std::string>& events_;
    long long end_, iteration_;
  };

  void resume_at(long long iteration) override {
    events.push_back("resume_at " + std::to_string(iteration));
  }
  void before_checkpoint(long long iteration, bool done) override {
    events.push_back("before " + std::to_string(iteration) + (done ? " done" : ""));
  }
  void after_step(long long iteration, bool done) override {
    events.push_back("after " + std::to_string(iteration) + (done ? " done" : ""));
    stop = iteration >= stop_at;
  }
  bool stopped_early() const override { return stop; }

  std::vector<std::string> events;
  long long stop_at = 1000;
  bool stop = false;
};

// Each step: its validations before its checkpoint, then the checkpoint and the snapshot, then
// those after them; a resumed run is offered its checkpoint's validation before its first step.
TEST(RunLoop, CallsTheValidatorAroundEachCheckpointAndAtAResume) {
  erd::testing::TempDir tmp;
  Events v;
  Events::Model model(v.events, 3, 1);
  RunOptions o = options(tmp.path(), 3, 2);
  o.keep_every = 2;
  o.resumed = true;
  NullProgress progress;
  run_training(model, v, o, progress);
  EXPECT_EQ(v.events, (std::vector<std::string>{"resume_at 1", "step 2", "before 2", "checkpoint 2",
                                                "snapshot-2.safetensors 2", "after 2", "step 3",
                                                "before 3 done", "checkpoint 3", "after 3 done"}));
  // A new run is offered no resumption; a validator that stops the run is asked before every
  // step.
  Events stopping;
  stopping.stop_at = 1;
  Events::Model fresh(stopping.events, 3, 0);
  run_training(fresh, stopping, options(tmp.path() / "fresh", 3, 5), progress);
  EXPECT_EQ(stopping.events, (std::vector<std::string>{"step 1", "before 1", "after 1"}));
}

// video-train's style: the sink's bar and a line every 50 iterations with the crops per
// second (frames_per_step a step), and no closing line.
TEST(RunLoop, PrintsTheCropsStyle) {
  erd::testing::TempDir tmp;
  FakeRun model(120);
  RunOptions o = options(tmp.path(), 120, 1000);
  o.progress = ProgressStyle::kCrops;
  o.frames_per_step = 4;
  std::ostringstream console;
  o.console = &console;
  NullProgress progress;
  run_training(model, o, progress);
  const std::string text = console.str();
  EXPECT_EQ(iter_lines(text), (std::vector<std::string>{"iter 50/120", "iter 100/120"})) << text;
  EXPECT_EQ(text.find("iter 50/120  loss 150  |g| 2.5  "), 0u) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2) << text;  // no closing line
  EXPECT_NE(text.find(" crops/s\n"), std::string::npos) << text;
}

TEST(RunLoop, QuietWritesNoLineButStillLogs) {
  erd::testing::TempDir tmp;
  FakeRun model(4);
  NullProgress progress;
  RunOptions o = held_out_options(tmp.path(), 4, 2);
  run_training(model, o, progress);  // o.console is nullptr
  EXPECT_EQ(first_cells(tmp.path() / "holdout.csv"), (std::vector<long long>{2, 4}));
  EXPECT_TRUE(fs::exists(tmp.path() / "best.safetensors"));
}

TEST(RunLoop, FormatsTheTimeLeft) {
  EXPECT_EQ(format_duration(0.0), "0m00s");
  EXPECT_EQ(format_duration(59.6), "1m00s");
  EXPECT_EQ(format_duration(3599.4), "59m59s");
  EXPECT_EQ(format_duration(3600.0), "1h00m");
  EXPECT_EQ(format_duration(3725.0), "1h02m");
  EXPECT_EQ(format_duration(-1.0), "?");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "?");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::quiet_NaN()), "?");
}

}  // namespace
}  // namespace erd::train
