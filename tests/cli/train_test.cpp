// End-to-end tests of `erd train`: a killed-and-resumed run ends bitwise where an
// uninterrupted one does, an existing run is never overwritten, and `erd eval` reads the
// checkpoint. Tiny networks on the real data, a few iterations each.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "erd/io/bvh.h"
#include "erd/io/safetensors.h"

#include "tests/test_util.h"

namespace erd {
namespace {

// Runs a shell command line; its exit status (-1 if killed), stdout and stderr in *out.
int shell(const std::string& cmd, std::string* out = nullptr) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  std::string text;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) text.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (out) *out = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run(const std::string& args, std::string* out = nullptr) {
  return shell(std::string(ERD_BINARY) + " " + args, out);
}

const char* kTiny =
    "train -q --model erd --encoder 16r,16 --lstm 16,16 --decoder 16r,8r --batch 8 --seq 30 "
    "--stride 50 "
    "--checkpoint-every 3 --validate-every 0 --noise 0:0.1 --seed 5";

// The tiny run's arguments on the data set `data`, into `out`.
std::string tiny_args(const std::filesystem::path& data, const std::filesystem::path& out) {
  return std::string(kTiny) + " --data " + data.string() + " --out " + out.string();
}

std::vector<std::vector<float>> params_of(const std::filesystem::path& file) {
  std::vector<std::vector<float>> out;
  for (const auto& t : io::read_safetensors(file).tensors) {
    if (t.dtype == io::DType::kF32) out.push_back(t.as_f32());
  }
  return out;
}

// With the default validation a trainer reads no file of the test subject
// (docs/spec/validation.md). This data set has every training subject's files and, for
// subject 5, files that are not exp-map data: a read of any of them fails the run, naming it.
// --validate-on test reads them, and says "test subject" in its progress line and its log.
TEST(CliTrainReal, TheDefaultValidationReadsNoFileOfTheTestSubject) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto data = tmp.path() / "data";
  std::filesystem::create_directories(data / "S5");
  for (int s : {1, 6, 7, 8, 9, 11}) {
    const std::string name = "S" + std::to_string(s);
    std::filesystem::create_directory_symlink(std::filesystem::absolute(dir / name), data / name);
  }
  for (const auto& e : std::filesystem::directory_iterator(dir / "S5"))
    erd::testing::write_text(data / "S5" / e.path().filename(), "not exp-map data\n");
  const std::string every = " --iterations 2 --validate-every 2 --checkpoint-every 2 --seed 5";
  for (const char* model :
       {"--model erd --encoder 8r --lstm 8 --decoder 8r --batch 4 --seq 30 --stride 50",
        "--model mlp --mlp-blocks 2 --batch 8"}) {
    const auto out = tmp.path() / (std::string(model).substr(8, 3) + "-default");
    std::string log;
    ASSERT_EQ(run(std::string("train ") + model + every + " --data " + data.string() + " --out " +
                      out.string(),
                  &log),
              0)
        << log;
    EXPECT_NE(log.find("held-out subject 9 at 2: score"), std::string::npos) << log;
    EXPECT_TRUE(std::filesystem::exists(out / "holdout.csv"));
    EXPECT_TRUE(std::filesystem::exists(out / "best.safetensors"));
    EXPECT_FALSE(std::filesystem::exists(out / "test.csv"));
  }
  const std::string erd =
      std::string("train --model erd --encoder 8r --lstm 8 --decoder 8r --batch 4 ") +
      "--seq 30 --stride 50 --validate-on test" + every;
  std::string log;
  EXPECT_NE(run(erd + " --data " + data.string() + " --out " + (tmp.path() / "t1").string(), &log),
            0);
  EXPECT_NE(log.find(data.string() + "/S5/"), std::string::npos) << log;
  const auto out = tmp.path() / "t2";
  ASSERT_EQ(run(erd + " --data " + dir.string() + " --out " + out.string(), &log), 0) << log;
  EXPECT_NE(log.find("test subject 5 at 2 (80/160/400 ms, reported only): walking"),
            std::string::npos)
      << log;
  EXPECT_NE(erd::testing::read_text(out / "test.csv").find("\n2,walking,"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out / "best.safetensors"));
  EXPECT_FALSE(std::filesystem::exists(out / "holdout.csv"));
  EXPECT_EQ(run("info --model " + (out / "checkpoint.safetensors").string(), &log), 0);
  EXPECT_NE(log.find("\"validated_on\":\"test\""), std::string::npos) << log;
  // A shipped model's record beside it says what it was selected on.
  std::filesystem::copy_file(out / "checkpoint.safetensors", tmp.path() / "shipped.safetensors");
  erd::testing::write_text(tmp.path() / "shipped.json",
                           R"({"model_selection": "none: the final iterate"})");
  EXPECT_EQ(run("info --model " + (tmp.path() / "shipped.safetensors").string(), &log), 0) << log;
  EXPECT_NE(log.find("model selection (" + (tmp.path() / "shipped.json").string() +
                     "): none: the final iterate"),
            std::string::npos)
      << log;
  // One choice at a time, and patience only on held-out data.
  EXPECT_NE(run(erd + " --holdout-subject 9 --data " + dir.string() + " --out " +
                    (tmp.path() / "t3").string(),
                &log),
            0);
  EXPECT_NE(log.find("one validation choice at a time"), std::string::npos) << log;
  EXPECT_NE(
      run(erd + " --patience 4 --data " + dir.string() + " --out " + (tmp.path() / "t4").string(),
          &log),
      0);
  EXPECT_NE(log.find("--patience needs held-out data to stop on"), std::string::npos) << log;
}

// A trained ERD and LSTM-3LR are printed beside the published numbers of their kind (Martinez
// et al.'s re-evaluation; the LSTM-3LR's are filed as "lstm-3lr") and, on walking, beside the
// ERD paper's Table 1 row.
TEST(CliTrain, TrainedErdAndLstm3lrAreShownBesideTheirPublishedNumbers) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string();
  struct Kind {
    const char* model;
    const char* layers;
    const char* published_80ms;
    const char* table1;
  };
  for (const Kind k : {Kind{"erd", " --encoder 8r --lstm 8 --decoder 8r",
                            "| walking | published | 0.93 |", "ERD paper Table 1 (ERD)"},
                       Kind{"lstm3lr", " --lstm 8,8", "| walking | published | 0.77 |",
                            "ERD paper Table 1 (LSTM-3LR)"}}) {
    const auto out = tmp.path() / k.model;
    std::string log;
    ASSERT_EQ(run(std::string("train -q --model ") + k.model + k.layers +
                      " --batch 4 --seq 30 --stride 50 --iterations 1 --validate-every 0 --seed 5" +
                      data + " --out " + out.string(),
                  &log),
              0)
        << log;
    ASSERT_EQ(run("eval -q --actions walking" + data + " --model " +
                      (out / "checkpoint.safetensors").string(),
                  &log),
              0)
        << log;
    EXPECT_NE(log.find(k.published_80ms), std::string::npos) << k.model << "\n" << log;
    EXPECT_NE(log.find(k.table1), std::string::npos) << k.model << "\n" << log;
  }
}

// One iteration of a tiny ERD trained on walking alone, on the data set `data`, into `out`.
std::string walking_only_erd(const std::filesystem::path& data, const std::filesystem::path& out) {
  return "train -q --model erd --encoder 8r --lstm 8 --decoder 8r --actions walking --batch 4 "
         "--seq 30 --stride 50 --iterations 1 --validate-every 0 --seed 5 --data " +
         data.string() + " --out " + out.string();
}

// A network's results say which evaluated actions it never trained on (its file records its
// training actions), and say nothing when it trained on all it is scored on.
TEST(CliTrain, EvalNotesTheActionsANetworkNeverTrainedOnOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string();
  std::string log;
  ASSERT_EQ(run(walking_only_erd(dir, tmp.path() / "walking-only"), &log), 0) << log;
  const std::string model =
      " --model " + (tmp.path() / "walking-only" / "checkpoint.safetensors").string();
  ASSERT_EQ(run("eval -q --actions walking,eating,smoking" + data + model, &log), 0) << log;
  EXPECT_NE(log.find("was trained on walking only; its rows of eating, smoking, and the means that "
                     "include them, are of actions it never saw"),
            std::string::npos)
      << log;
  ASSERT_EQ(run("eval -q --actions walking" + data + model, &log), 0) << log;
  EXPECT_EQ(log.find("never saw"), std::string::npos) << log;
}

// erd info --model tells a checkpoint (resumable, F32) from a shipped model (F16, no
// training state), and refuses a file that is not an erd model, naming it.
TEST(CliTrain, InfoDescribesACheckpointAndTheModelExportedFromItOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto out = tmp.path() / "run";
  std::string log;
  ASSERT_EQ(run(walking_only_erd(dir, out), &log), 0) << log;
  const std::string checkpoint = (out / "checkpoint.safetensors").string();
  ASSERT_EQ(run("info --model " + checkpoint, &log), 0) << log;
  for (const char* line :
       {"model: erd\n", "(F32 ", "training state: yes", "trained on: walking\n", "provenance: {"}) {
    EXPECT_NE(log.find(line), std::string::npos) << line << "\n" << log;
  }
  const std::string half = (tmp.path() / "half.safetensors").string();
  ASSERT_EQ(run("export -q --half --model " + checkpoint + " --out " + half, &log), 0) << log;
  ASSERT_EQ(run("info --model " + half, &log), 0) << log;
  EXPECT_NE(log.find("(F16 "), std::string::npos) << log;
  EXPECT_NE(log.find("training state: none"), std::string::npos) << log;
  const auto text = tmp.path() / "notes.safetensors";
  std::ofstream(text) << "not a model";
  EXPECT_EQ(run("info --model " + text.string(), &log), 1) << log;
  EXPECT_NE(log.find(text.string()), std::string::npos) << log;
}

TEST(CliTrain, ResumedRunEndsBitwiseWhereAnUninterruptedOneDoesOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string();
  const auto a = tmp.path() / "a", b = tmp.path() / "b";
  std::string log;
  ASSERT_EQ(run(std::string(kTiny) + data + " --iterations 8 --out " + a.string(), &log), 0) << log;
  ASSERT_EQ(run(std::string(kTiny) + data + " --iterations 5 --out " + b.string(), &log), 0) << log;
  ASSERT_EQ(run(std::string(kTiny) + data + " --iterations 8 --resume --out " + b.string(), &log),
            0)
      << log;
  EXPECT_EQ(params_of(a / "checkpoint.safetensors"), params_of(b / "checkpoint.safetensors"));

  // An existing run is not overwritten without --resume.
  EXPECT_EQ(run(std::string(kTiny) + data + " --iterations 8 --out " + a.string(), &log), 2);
  EXPECT_NE(log.find("pass --resume"), std::string::npos) << log;

  // The checkpoint is a model erd eval can score.
  const auto model = (a / "checkpoint.safetensors").string();
  ASSERT_EQ(run("eval -q --format csv --actions walking" + data + " --model " +
                    (a / "checkpoint.safetensors").string(),
                &log),
            0)
      << log;
  EXPECT_NE(log.find("erd (" + model + "),walking,ok,"), std::string::npos) << log;

  // predict writes exp-map text that the reader takes back (99 values a line).
  const auto pred = tmp.path() / "pred.txt";
  ASSERT_EQ(run("predict --action walking --window 2 --frames 100" + data + " --model " + model +
                    " --out " + pred.string(),
                &log),
            0)
      << log;
  EXPECT_NE(log.find("Euler-angle error against the ground truth: 80 ms"), std::string::npos)
      << log;
  std::ifstream in(pred);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 98);
  }
  EXPECT_EQ(lines, 100);
  // ... and a prefix from that file works too; generate reports its two checks.
  ASSERT_EQ(
      run("predict --input " + pred.string() + " --input-fps 25 --frames 3 --model " + model, &log),
      0)
      << log;
  ASSERT_EQ(run("generate --seconds 2" + data + " --model " + model + " --out " +
                    (tmp.path() / "g.txt").string(),
                &log),
            0)
      << log;
  EXPECT_NE(log.find("mean joint speed over the last 2.0 s"), std::string::npos) << log;
  // The default prefix is a walking test window: its speed is compared with walking's.
  EXPECT_NE(log.find("(training data of walking:"), std::string::npos) << log;
  EXPECT_NE(log.find("mean joint acceleration over the last 2.0 s"), std::string::npos) << log;
  EXPECT_NE(log.find("distance to the nearest training pose"), std::string::npos) << log;

  // A .bvh output is BVH; export --motion turns exp-map text into BVH too.
  const auto bvh = (tmp.path() / "pred.bvh").string();
  ASSERT_EQ(
      run("predict -q --action walking --frames 20" + data + " --model " + model + " --out " + bvh,
          &log),
      0)
      << log;
  EXPECT_EQ(io::read_bvh(bvh).frames, 20);
  ASSERT_EQ(run("export -q --motion " + pred.string() + " --fps 25 --out " + bvh, &log), 0) << log;
  EXPECT_EQ(io::read_bvh(bvh).frames, 100);

  // export --half writes a model of F16 parameters, without the training state.
  const auto half = (tmp.path() / "half.safetensors").string();
  ASSERT_EQ(run("export -q --half --model " + model + " --out " + half, &log), 0) << log;
  EXPECT_EQ(io::read_safetensors(half).at("output.weight").dtype, io::DType::kF16);
  EXPECT_EQ(io::read_safetensors(half).find("optim.sgd_velocity"), nullptr);
  ASSERT_EQ(run("predict -q --action walking --frames 10" + data + " --model " + half, &log), 0)
      << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 10);
  // --dtype bf16 the same in BF16; reading widens it exactly, so the file's values are the
  // checkpoint's to BF16's 8 significant bits; --half and --dtype together are refused.
  const auto bf16 = (tmp.path() / "bf16.safetensors").string();
  ASSERT_EQ(run("export -q --dtype bf16 --model " + model + " --out " + bf16, &log), 0) << log;
  const io::Safetensors narrow_file = io::read_safetensors(bf16);
  const io::Tensor& w = narrow_file.at("output.weight");
  EXPECT_EQ(w.dtype, io::DType::kBF16);
  const std::vector<float> full = io::read_safetensors(model).at("output.weight").as_f32();
  const std::vector<float> narrow = w.as_f32();
  ASSERT_EQ(narrow.size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i)
    ASSERT_LE(std::abs(narrow[i] - full[i]), std::abs(full[i]) / 256.0f) << i;
  ASSERT_EQ(run("predict -q --action walking --frames 10" + data + " --model " + bf16, &log), 0)
      << log;
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 10);
  EXPECT_NE(run("export -q --half --dtype bf16 --model " + model + " --out " + bf16, &log), 0);
}

// Early stopping on held-out tails (--holdout): a resumed run keeps the same best as an
// uninterrupted one, also when it was killed between a checkpoint and that iteration's
// validation; --patience stops, and a stopped run stays stopped; bad uses are refused.
TEST(CliTrain, HoldoutKeepsTheSameBestThroughResumesAndStopsOnPatienceOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string plain =
      " --model lstm3lr --lstm 16,16 --batch 4 --seq 30 --checkpoint-every 2 --seed 3 --data " +
      dir.string();
  const std::string recipe = plain + " --validate-every 4 --holdout 150";
  const std::string base = "train -q" + recipe;
  const auto a = tmp.path() / "a", b = tmp.path() / "b", c = tmp.path() / "c";
  std::string log;
  ASSERT_EQ(run(base + " --iterations 12 --out " + a.string(), &log), 0) << log;
  ASSERT_EQ(run(base + " --iterations 6 --out " + b.string(), &log), 0) << log;
  ASSERT_EQ(run(base + " --iterations 12 --resume --out " + b.string(), &log), 0) << log;
  const std::string ref = erd::testing::read_text(a / "holdout.csv");
  EXPECT_EQ(std::count(ref.begin(), ref.end(), '\n'), 1 + 3 * 3) << ref;  // 4, 8, 12
  EXPECT_EQ(erd::testing::read_text(b / "holdout.csv"), ref);
  EXPECT_EQ(params_of(a / "best.safetensors"), params_of(b / "best.safetensors"));
  // best.safetensors is a model (no training state) that eval reads.
  EXPECT_EQ(io::read_safetensors(a / "best.safetensors").find("optim.sgd_velocity"), nullptr);
  ASSERT_EQ(run("eval -q --format csv --actions walking --data " + dir.string() + " --model " +
                    (a / "best.safetensors").string(),
                &log),
            0)
      << log;

  // Killed after the checkpoint of 8 but before its rows were logged: validated again.
  ASSERT_EQ(run(base + " --iterations 8 --out " + c.string(), &log), 0) << log;
  const std::string at8 = erd::testing::read_text(c / "holdout.csv");
  erd::testing::write_text(c / "holdout.csv", at8.substr(0, at8.find("\n8,") + 1));
  ASSERT_EQ(run(base + " --iterations 12 --resume --out " + c.string(), &log), 0) << log;
  EXPECT_EQ(erd::testing::read_text(c / "holdout.csv"), ref);
  EXPECT_EQ(params_of(c / "best.safetensors"), params_of(a / "best.safetensors"));

  // --patience 4 on a log whose best is not the last: the run stops there, and says so.
  const auto p = tmp.path() / "p";
  std::filesystem::create_directories(p);
  for (const char* f : {"checkpoint.safetensors", "log.csv", "holdout.csv"})
    std::filesystem::copy_file(a / f, p / f);
  const std::string errors = erd::testing::read_text(p / "holdout.csv");
  // Make 4 the best by far: the run (at 12) is 8 iterations past it.
  std::string edited = errors;
  const auto row4 = edited.find("\n4,walking,") + 1;
  edited.replace(row4, edited.find('\n', row4) - row4, "4,walking,0,0,0,0,0,0");
  erd::testing::write_text(p / "holdout.csv", edited);
  ASSERT_EQ(
      run("train" + recipe + " --patience 4 --iterations 20 --resume --out " + p.string(), &log), 0)
      << log;
  EXPECT_NE(log.find("stopped at iteration 12, 8 iterations after the lowest held-out error "
                     "(iteration 4; --patience 4)"),
            std::string::npos)
      << log;
  EXPECT_EQ(erd::testing::read_text(p / "log.csv"), erd::testing::read_text(a / "log.csv"));

  // A bad row is named by file and line.
  erd::testing::write_text(p / "holdout.csv",
                           errors.substr(0, errors.find('\n') + 1) + "4,walking,x\n");
  EXPECT_EQ(run(base + " --iterations 20 --resume --out " + p.string(), &log), 1) << log;
  EXPECT_NE(log.find("holdout.csv:2: expected iteration,action,80,"), std::string::npos) << log;

  // Resuming needs the same held-out part; the CRBM and short tails are refused.
  EXPECT_EQ(
      run("train -q" + plain + " --validate-every 4 --iterations 20 --resume --out " + a.string(),
          &log),
      2);
  EXPECT_NE(log.find("was trained with --validate-on tails:150; --resume needs the same (now "
                     "--validate-on subject:9)"),
            std::string::npos)
      << log;
  const std::string x = " --iterations 4 --out " + (tmp.path() / "x").string();
  EXPECT_EQ(run("train -q" + plain + " --validate-every 4 --holdout 100" + x, &log), 2);
  EXPECT_NE(log.find("a held-out window needs 150 frames"), std::string::npos) << log;
  EXPECT_EQ(run("train -q" + plain + " --validate-every 3 --holdout 150" + x, &log), 2);
  EXPECT_NE(log.find("a multiple of --checkpoint-every"), std::string::npos) << log;
  EXPECT_EQ(run("train -q --model crbm --holdout 150 --epochs 1 --data " + dir.string() +
                    " --out " + (tmp.path() / "x").string(),
                &log),
            2);
  EXPECT_NE(log.find("--holdout: the crbm does not validate"), std::string::npos) << log;
}

// The numbers after the first `skip` comma-separated cells of a CSV line.
std::vector<double> csv_numbers(const std::string& line, int skip) {
  std::vector<double> out;
  std::size_t pos = 0;
  for (int cell = 0; pos != std::string::npos; ++cell) {
    const std::size_t comma = line.find(',', pos);
    if (cell >= skip) out.push_back(std::stod(line.substr(pos, comma - pos)));
    pos = comma == std::string::npos ? comma : comma + 1;
  }
  return out;
}

// The line of `text` that holds `needle` first (empty if none).
std::string line_with(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return "";
  const std::size_t newline = text.rfind('\n', at);
  const std::size_t start = newline == std::string::npos ? 0 : newline + 1;
  return text.substr(start, text.find('\n', start) - start);
}

// erd eval --holdout's CSV rows (walking, eating) equal the run's holdout.csv rows at iteration.
void expect_eval_rows_match_holdout(const std::string& log, const std::string& holdout,
                                    int iteration) {
  for (const std::string action : {"walking", "eating"}) {
    const std::string row = line_with(log, "," + action + ",ok,");
    const std::vector<double> got = csv_numbers(row, 3);
    const std::vector<double> want =
        csv_numbers(line_with(holdout, "\n" + std::to_string(iteration) + "," + action + ","), 2);
    ASSERT_EQ(got.size(), 6u) << row;
    ASSERT_EQ(want.size(), 6u) << holdout;
    for (std::size_t h = 0; h < 6; ++h) EXPECT_NEAR(got[h], want[h], 1e-12) << action << " " << h;
  }
}

// --keep-every leaves a model file of every N-th iteration; erd eval --holdout scores one on
// the very windows erd train validated it on (the same numbers as holdout.csv), and erd
// export --average makes one network of their mean parameters.
TEST(CliTrain, SnapshotsAreScoredOnTheHeldOutTailsAndAveragedOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string();
  const auto a = tmp.path() / "a";
  std::string log;
  ASSERT_EQ(run("train -q --model lstm3lr --lstm 16,16 --batch 4 --seq 30 --checkpoint-every 2 "
                "--seed 3 --validate-every 4 --holdout 150 --keep-every 4 --iterations 8 "
                "--actions walking,eating" +
                    data + " --out " + a.string(),
                &log),
            0)
      << log;
  for (const char* f : {"snapshot-4.safetensors", "snapshot-8.safetensors"})
    EXPECT_TRUE(std::filesystem::exists(a / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(a / "snapshot-2.safetensors"));
  // The last snapshot holds the parameters of the last checkpoint (and no training state).
  const auto exported = tmp.path() / "exported.safetensors";
  ASSERT_EQ(run("export -q --model " + (a / "checkpoint.safetensors").string() + " --out " +
                    exported.string(),
                &log),
            0)
      << log;
  const auto s4 = params_of(a / "snapshot-4.safetensors"),
             s8 = params_of(a / "snapshot-8.safetensors");
  EXPECT_EQ(s8, params_of(exported));
  EXPECT_EQ(io::read_safetensors(a / "snapshot-8.safetensors").find("optim.sgd_velocity"), nullptr);

  const std::string holdout = erd::testing::read_text(a / "holdout.csv");
  ASSERT_EQ(run("eval -q --holdout 150 --format csv --actions walking,eating" + data + " --model " +
                    (a / "snapshot-4.safetensors").string(),
                &log),
            0)
      << log;
  expect_eval_rows_match_holdout(log, holdout, 4);
  // Without --actions the held-out data is that of the file's training actions, as erd train
  // scored it; files trained on other actions than each other need --actions.
  const std::string snap4 = (a / "snapshot-4.safetensors").string();
  ASSERT_EQ(
      run("eval -q --holdout 150 --format csv" + data + " --model " + snap4 + ",zero-velocity",
          &log),
      0)
      << log;
  expect_eval_rows_match_holdout(log, holdout, 4);
  EXPECT_EQ(log.find(",smoking,"), std::string::npos) << log;
  const auto w = tmp.path() / "w";
  ASSERT_EQ(run("train -q --model lstm3lr --lstm 16,16 --batch 4 --seq 30 --iterations 1 "
                "--checkpoint-every 1 --actions walking" +
                    data + " --out " + w.string(),
                &log),
            0)
      << log;
  EXPECT_EQ(run("eval -q --holdout 150" + data + " --model " + snap4 + "," +
                    (w / "checkpoint.safetensors").string(),
                &log),
            2);
  EXPECT_NE(log.find(" on walking; name the held-out actions with --actions"), std::string::npos)
      << log;
  EXPECT_NE(log.find("error: --holdout: "), std::string::npos) << log;
  // The message names the flag the user gave.
  EXPECT_EQ(run("eval -q --holdout-subject 9" + data + " --model " + snap4 + "," +
                    (w / "checkpoint.safetensors").string(),
                &log),
            2);
  EXPECT_NE(log.find("--holdout-subject: "), std::string::npos) << log;
  EXPECT_EQ(log.find("--holdout: "), std::string::npos) << log;
  ASSERT_EQ(run("eval -q --holdout 150 --actions walking,eating" + data + " --model " +
                    (a / "snapshot-4.safetensors").string(),
                &log),
            0)
      << log;
  EXPECT_NE(log.find("the held-out data of the training set (erd train --holdout: the tails of "
                     "the training files, or --holdout-subject: all files of one subject; not "
                     "subject 5), every start 50 frames apart"),
            std::string::npos)
      << log;
  // The score erd train logged for iteration 4, the mean of the 2 x 6 numbers, is named.
  double score = 0.0;
  for (const std::string action : {"walking", "eating"})
    for (double e : csv_numbers(line_with(holdout, "\n4," + action + ","), 2)) score += e / 12.0;
  char named[64];
  std::snprintf(named, sizeof named, ": held-out score %.4f (erd train's", score);
  EXPECT_NE(log.find(named), std::string::npos) << named << "\n" << log;
  EXPECT_EQ(log.find("published"), std::string::npos) << log;  // published rows are subject 5's
  ASSERT_EQ(run("eval -q --holdout 150" + data + " --model " + snap4, &log), 0) << log;
  EXPECT_NE(log.find(named), std::string::npos) << named << "\n" << log;
  EXPECT_NE(log.find("held-out actions: walking, eating, those the model files were trained on"),
            std::string::npos)
      << log;

  const auto avg = tmp.path() / "avg.safetensors";
  ASSERT_EQ(run("export -q --average --model " + (a / "snapshot-4.safetensors").string() + "," +
                    (a / "snapshot-8.safetensors").string() + " --out " + avg.string(),
                &log),
            0)
      << log;
  const auto mean = params_of(avg);
  ASSERT_EQ(mean.size(), s4.size());
  bool differs = false;
  for (std::size_t t = 0; t < mean.size(); ++t) {
    ASSERT_EQ(mean[t].size(), s4[t].size());
    for (std::size_t i = 0; i < mean[t].size(); ++i) {
      const double m = (static_cast<double>(s4[t][i]) + s8[t][i]) / 2.0;
      EXPECT_NEAR(mean[t][i], m, 1e-7 * (1.0 + std::abs(m)));
      differs = differs || s4[t][i] != s8[t][i];
    }
  }
  EXPECT_TRUE(differs);  // the two snapshots are not the same parameters
  ASSERT_EQ(run("info --model " + avg.string(), &log), 0) << log;
  EXPECT_NE(log.find("\"average_of\":[{\"file\":"), std::string::npos) << log;
  EXPECT_NE(log.find("trained on: walking, eating"), std::string::npos) << log;

  // Misuse is named.
  EXPECT_EQ(run("export -q --average --model " + (a / "snapshot-4.safetensors").string() +
                    " --out " + avg.string(),
                &log),
            2);
  EXPECT_NE(log.find("give two or more comma-separated --model files"), std::string::npos) << log;
  EXPECT_EQ(run("eval -q --holdout 150 --protocol w256 --actions walking" + data, &log), 2);
  EXPECT_NE(log.find("--holdout chooses its own windows"), std::string::npos) << log;
  EXPECT_EQ(run("train -q --model mlp --keep-every 4 --iterations 4" + data + " --out " +
                    (tmp.path() / "x").string(),
                &log),
            2);
  EXPECT_NE(log.find("--keep-every: snapshots are for erd, erd-gmm and lstm3lr"), std::string::npos)
      << log;
}

// --holdout-subject: a training subject held out whole is validated on as the tails are, erd
// eval --holdout-subject scores a model on the same windows, and the choice is part of the run.
TEST(CliTrain, AHeldOutSubjectIsValidatedOnAndScoredByEvalOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string() + " --actions walking,eating";
  const auto a = tmp.path() / "a";
  const std::string base =
      "train -q --model lstm3lr --lstm 16,16 --batch 4 --seq 30 "
      "--checkpoint-every 2 --seed 3 --validate-every 2 --keep-every 2";
  std::string log;
  ASSERT_EQ(run(base + " --holdout-subject 9 --iterations 2" + data + " --out " + a.string(), &log),
            0)
      << log;
  const std::string holdout = erd::testing::read_text(a / "holdout.csv");
  const std::string provenance =
      io::read_safetensors(a / "snapshot-2.safetensors").meta("erd.provenance").value_or("");
  EXPECT_NE(provenance.find("\"holdout_subject\":9"), std::string::npos) << provenance;
  ASSERT_EQ(run("eval -q --holdout-subject 9 --format csv" + data + " --model " +
                    (a / "snapshot-2.safetensors").string(),
                &log),
            0)
      << log;
  expect_eval_rows_match_holdout(log, holdout, 2);
  // Other windows than the tails': subject 9's whole files.
  ASSERT_EQ(run("eval -q --holdout 150 --format csv" + data + " --model " +
                    (a / "snapshot-2.safetensors").string(),
                &log),
            0)
      << log;
  EXPECT_NE(csv_numbers(line_with(log, ",walking,ok,"), 3),
            csv_numbers(line_with(holdout, "\n2,walking,"), 2));

  // The held-out part is fixed for a resume and a fine-tune, and one at a time.
  EXPECT_EQ(
      run(base + " --holdout 150 --iterations 4 --resume" + data + " --out " + a.string(), &log),
      2);
  EXPECT_NE(log.find("was trained with --validate-on subject:9; --resume needs the same (now "
                     "--validate-on tails:150)"),
            std::string::npos)
      << log;
  EXPECT_EQ(run("train -q --model lstm3lr --batch 4 --seq 30 --checkpoint-every 1 "
                "--validate-every 1 --holdout-subject 11 --iterations 1" +
                    data + " --init " + (a / "snapshot-2.safetensors").string() + " --out " +
                    (tmp.path() / "b").string(),
                &log),
            2);
  EXPECT_NE(log.find("a fine-tune of it needs the same (now --validate-on subject:11)"),
            std::string::npos)
      << log;
  EXPECT_EQ(run(base + " --holdout-subject 9 --holdout 150 --iterations 2" + data + " --out " +
                    (tmp.path() / "c").string(),
                &log),
            2);
  EXPECT_NE(log.find("one validation choice at a time"), std::string::npos) << log;
  EXPECT_EQ(run(base + " --holdout-subject 5 --iterations 2" + data + " --out " +
                    (tmp.path() / "d").string(),
                &log),
            2);
  EXPECT_EQ(run("eval -q --holdout-subject 9 --holdout 150" + data, &log), 2);
  EXPECT_NE(log.find("one held-out set at a time"), std::string::npos) << log;
}

// Under --precision bf16 the products run in BF16 (nn/precision.h): the run trains, its files
// say so in their provenance (an F32 run's say nothing, as before), and its parameters differ
// from the F32 run's after the same iterations, by a little. Where the CPU has no BF16 units
// the run warns once and is the F32 run.
TEST(CliTrain, ABf16RunRecordsItsPrecisionAndStaysNearTheF32RunOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string args =
      "train -q --model lstm3lr --lstm 32,32 --batch 8 --seq 30 --iterations 4 "
      "--checkpoint-every 4 --validate-every 0 --seed 3 --actions walking --data " +
      dir.string();
  std::string log;
  ASSERT_EQ(run(args + " --out " + (tmp.path() / "f32").string(), &log), 0) << log;
  ASSERT_EQ(run("--precision bf16 " + args + " --out " + (tmp.path() / "bf16").string(), &log), 0)
      << log;
  const bool emulated = log.find("no AVX-512 BF16") != std::string::npos;
  const auto f32_file = tmp.path() / "f32" / "checkpoint.safetensors";
  const auto bf16_file = tmp.path() / "bf16" / "checkpoint.safetensors";
  const std::string f32_prov = io::read_safetensors(f32_file).meta("erd.provenance").value_or("");
  const std::string bf16_prov = io::read_safetensors(bf16_file).meta("erd.provenance").value_or("");
  EXPECT_EQ(f32_prov.find("precision"), std::string::npos) << f32_prov;
  if (emulated) GTEST_SKIP() << "this CPU has no AVX-512 BF16 instructions: " << log;
  EXPECT_NE(bf16_prov.find("\"precision\":\"bf16\""), std::string::npos) << bf16_prov;
  const auto a = params_of(f32_file), b = params_of(bf16_file);
  ASSERT_EQ(a.size(), b.size());
  double diff = 0, norm = 0;
  for (std::size_t t = 0; t < a.size(); ++t) {
    for (std::size_t i = 0; i < a[t].size(); ++i) {
      diff += (double(a[t][i]) - b[t][i]) * (double(a[t][i]) - b[t][i]);
      norm += double(a[t][i]) * a[t][i];
    }
  }
  EXPECT_GT(diff, 0.0) << "the BF16 run's parameters equal the F32 run's";
  EXPECT_LT(std::sqrt(diff / norm), 1e-2);
  // A precision erd does not have is a usage error naming the choices.
  ASSERT_EQ(run("--precision fp16 info", &log), 2);
  EXPECT_NE(log.find("fp16"), std::string::npos) << log;
}

// A fine-tune (--init) of the ERD family starts from the file exactly: at learning rate 0 its
// parameters stay the file's and its first held-out row is the file's own (the same statistics
// and tails), an average's --holdout is its snapshots', and misuse is named.
TEST(CliTrain, AFineTuneStartsFromTheFileItsStatisticsAndItsHeldOutTailsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string data = " --data " + dir.string() + " --actions walking,eating";
  const std::string base =
      "train -q --model lstm3lr --lstm 16,16 --batch 4 --seq 30 "
      "--checkpoint-every 2 --validate-every 4 --holdout 150";
  const auto a = tmp.path() / "a";
  std::string log;
  ASSERT_EQ(
      run(base + " --seed 3 --keep-every 4 --iterations 8" + data + " --out " + a.string(), &log),
      0)
      << log;
  const std::string s4 = (a / "snapshot-4.safetensors").string();
  const std::string tune =
      "train -q --model lstm3lr --batch 4 --seq 30 --checkpoint-every 1 "
      "--validate-every 1 --holdout 150 --seed 9" +
      data + " --init ";

  // Learning rate 0: the parameters and the held-out scores are the file's.
  const auto b = tmp.path() / "b";
  ASSERT_EQ(run(tune + s4 + " --lr 0 --iterations 1 --out " + b.string(), &log), 0) << log;
  const io::Safetensors start = io::read_safetensors(s4);
  const io::Safetensors tuned = io::read_safetensors(b / "checkpoint.safetensors");
  for (const io::Tensor& t : start.tensors) {
    ASSERT_NE(tuned.find(t.name), nullptr) << t.name;
    EXPECT_EQ(tuned.at(t.name).bytes, t.bytes) << t.name;
  }
  const std::string held = erd::testing::read_text(a / "holdout.csv");
  const std::string tuned_held = erd::testing::read_text(b / "holdout.csv");
  for (const std::string action : {"walking", "eating"}) {
    const std::vector<double> want = csv_numbers(line_with(held, "\n4," + action + ","), 2);
    const std::vector<double> got = csv_numbers(line_with(tuned_held, "\n1," + action + ","), 2);
    ASSERT_EQ(want.size(), 6u) << held;
    EXPECT_EQ(got, want) << tuned_held;
  }
  const std::string recipe = tuned.meta("erd.train_config").value_or("");
  EXPECT_NE(recipe.find("\"init\":\"" + s4 + "\""), std::string::npos) << recipe;

  // A learning rate moves them, and the fine-tune resumes like any run.
  const auto c = tmp.path() / "c";
  ASSERT_EQ(run(tune + s4 + " --lr 1e-3 --iterations 1 --out " + c.string(), &log), 0) << log;
  ASSERT_EQ(run(tune + s4 + " --lr 1e-3 --iterations 2 --resume --out " + c.string(), &log), 0)
      << log;
  EXPECT_NE(params_of(c / "checkpoint.safetensors"), params_of(s4));
  EXPECT_EQ(run(tune + (a / "snapshot-8.safetensors").string() +
                    " --lr 1e-3 --iterations 3 --resume --out " + c.string(),
                &log),
            2);
  EXPECT_NE(log.find("--init differ"), std::string::npos) << log;

  // A posture jitter is part of the recipe: saved in the checkpoint, fixed for a resume.
  const auto j = tmp.path() / "j";
  ASSERT_EQ(run(tune + s4 + " --posture-jitter 0.5 --iterations 1 --out " + j.string(), &log), 0)
      << log;
  const std::string jittered =
      io::read_safetensors(j / "checkpoint.safetensors").meta("erd.train_config").value_or("");
  EXPECT_NE(jittered.find("\"posture_jitter\":0.5"), std::string::npos) << jittered;
  EXPECT_EQ(recipe.find("posture_jitter"), std::string::npos) << recipe;
  EXPECT_EQ(
      run(tune + s4 + " --posture-jitter 0.2 --iterations 2 --resume --out " + j.string(), &log),
      2);
  EXPECT_NE(log.find("--posture-jitter differ"), std::string::npos) << log;

  // An average carries its snapshots' --holdout.
  const auto avg = tmp.path() / "avg.safetensors";
  ASSERT_EQ(run("export -q --average --half --model " + s4 + "," +
                    (a / "snapshot-8.safetensors").string() + " --out " + avg.string(),
                &log),
            0)
      << log;
  ASSERT_EQ(run(tune + avg.string() + " --iterations 1 --out " + (tmp.path() / "d").string(), &log),
            0)
      << log;

  // Misuse is named.
  const std::string other = " --iterations 1 --out " + (tmp.path() / "e").string();
  EXPECT_EQ(run(tune + s4 + " --lstm 8,8" + other, &log), 2);
  EXPECT_NE(log.find("the model configuration is the file's, and --lstm differ"), std::string::npos)
      << log;
  EXPECT_EQ(run("train -q --model erd --checkpoint-every 1 --validate-every 1 --holdout 150" +
                    data + " --init " + s4 + other,
                &log),
            2);
  EXPECT_NE(log.find("is an lstm3lr and this run's --model is erd"), std::string::npos) << log;
  EXPECT_EQ(run("train -q --model crbm --posture-jitter 0.5" + data + other, &log), 2);
  EXPECT_NE(log.find("--posture-jitter: for erd, erd-gmm and lstm3lr"), std::string::npos) << log;
  EXPECT_EQ(
      run("train -q --model lstm3lr --validate-every 0" + data + " --init " + s4 + other, &log), 2);
  EXPECT_NE(log.find("was trained with --validate-on tails:150; a fine-tune of it needs the same "
                     "(now nothing held out"),
            std::string::npos)
      << log;
}

TEST(CliTrain, SurvivesSigkillAtRandomPointsAndEndsBitwiseEqualOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string args =
      " train -q --model erd --encoder 16r,16 --lstm 16,16 --decoder 16r,8r --batch 8 --seq 30 "
      "--stride 50 --checkpoint-every 1 --validate-every 0 --noise 0:0.1 --seed 5 --iterations 16"
      " --data " +
      dir.string() + " --out ";
  const auto a = tmp.path() / "a", b = tmp.path() / "b";
  std::string log;
  ASSERT_EQ(run(args.substr(1) + a.string(), &log), 0) << log;
  // A kill inside the third checkpoint write: the temporary file is complete, the rename
  // never happens.
  const std::string bin = std::string(ERD_BINARY);
  auto shell = [&](const std::string& prefix, bool resume) {
    const std::string cmd =
        prefix + bin + args + b.string() + (resume ? " --resume" : "") + " 2>&1";
    return std::system(cmd.c_str());
  };
  EXPECT_NE(shell("ERD_FAULT_KILL_IN_WRITE=3 ", false), 0);
  bool tmp_left = false;
  for (const auto& e : std::filesystem::directory_iterator(b))
    tmp_left |= e.path().filename().string().starts_with(".checkpoint.safetensors.tmp-");
  EXPECT_TRUE(tmp_left) << "the kill did not land inside the checkpoint write";
  EXPECT_EQ(io::read_safetensors(b / "checkpoint.safetensors").meta("erd.model").value_or(""),
            "erd");
  // Then SIGKILL at random moments until a run gets to the end.
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> ms(50, 400);
  int kills = 0;
  for (int attempt = 0; attempt < 40; ++attempt) {
    const int status = shell("timeout -s KILL " + std::to_string(ms(gen) / 1000.0) + " ", true);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) break;
    ++kills;
  }
  ASSERT_EQ(shell("", true), 0);  // finished (a no-op if the loop's last run completed)
  EXPECT_GT(kills, 0);
  EXPECT_EQ(params_of(a / "checkpoint.safetensors"), params_of(b / "checkpoint.safetensors"));
  // The log holds every iteration once, in order, each row complete: what was logged after
  // the last checkpoint of a killed run was trimmed before the resumed run logged it again.
  std::ifstream csv(b / "log.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "iteration,loss,grad_norm,lr,noise,seconds");
  int expected = 1;
  while (std::getline(csv, line)) {
    EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(expected)) << line;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 5) << line;
    ++expected;
  }
  EXPECT_EQ(expected, 17);
}

TEST(CliTrain, AnExplodingLossStopsWithTheLastGoodCheckpointOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto a = tmp.path() / "a", c = tmp.path() / "c";
  const std::string data = " --data " + dir.string();
  std::string log;
  // A learning rate of 1e30: the first loss is finite, the first update sends the weights to
  // ~1e31 and the second loss overflows. The run stops with exit 1 and keeps the checkpoint
  // of iteration 1, whose weights are finite.
  const std::string exploding =
      "train -q --model erd --encoder 16r,16 --lstm 16,16 --decoder 16r,8r --batch 8 --seq 30 "
      "--stride 50 --checkpoint-every 1 --validate-every 0 --noise 0:0.1 --seed 5 --lr 1e30 "
      "--iterations 6" +
      data + " --out " + c.string();
  EXPECT_EQ(run(exploding, &log), 1) << log;
  EXPECT_NE(log.find("iteration 2: loss is not finite"), std::string::npos) << log;
  const io::Safetensors st = io::read_safetensors(c / "checkpoint.safetensors");
  EXPECT_NE(st.meta("erd.train_state").value_or("").find("\"iteration\":1,"), std::string::npos);
  for (const auto& p : params_of(c / "checkpoint.safetensors"))
    for (float v : p) ASSERT_TRUE(std::isfinite(v));
  // A resumed run keeps its recipe: a flag that would change it is a usage error, not
  // silently ignored.
  ASSERT_EQ(run(std::string(kTiny) + data + " --iterations 3 --out " + a.string(), &log), 0) << log;
  EXPECT_EQ(run(std::string(kTiny) + data + " --iterations 9 --resume --lr 0.5 --out " + a.string(),
                &log),
            2)
      << log;
  EXPECT_NE(log.find("--resume continues the recipe saved in the checkpoint, and --lr differ"),
            std::string::npos)
      << log;
}

TEST(CliTrain, AFailedCheckpointWriteKeepsThePreviousOneOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto c = tmp.path() / "c";
  const std::string args = tiny_args(dir, c);
  std::string log;
  ASSERT_EQ(run(args + " --iterations 3", &log), 0) << log;
  const auto before = params_of(c / "checkpoint.safetensors");
  // Files may grow to 8 KiB only (the checkpoint is larger): the write fails with EFBIG.
  std::string text;
  EXPECT_EQ(shell("bash -c 'ulimit -f 8; trap \"\" XFSZ; exec " + std::string(ERD_BINARY) + " " +
                      args + " --iterations 6 --resume'",
                  &text),
            1)
      << text;
  EXPECT_NE(text.find("checkpoint.safetensors: write failed: File too large"), std::string::npos)
      << text;
  EXPECT_EQ(params_of(c / "checkpoint.safetensors"), before);
  for (const auto& e : std::filesystem::directory_iterator(c))
    EXPECT_FALSE(e.path().filename().string().starts_with(".checkpoint")) << e.path();
}

// A full disk (ENOSPC): the run folder is a 100 KiB tmpfs holding the checkpoint of iteration 3
// with room for the logs but not for a second checkpoint beside it, mounted in a private
// mount namespace (`unshare -rm`: no privileges needed where user namespaces are allowed,
// skipped where they are not). The resumed run must fail naming the file, and leave the old
// checkpoint whole and no temporary file.
TEST(CliTrain, AFullDiskKeepsThePreviousCheckpointOnRealData) {
  ERD_REQUIRE_DATA(dir);
  if (shell("unshare -rm mount -t tmpfs tmpfs /tmp") != 0)
    GTEST_SKIP() << "no private mount namespace here (unshare -rm)";
  erd::testing::TempDir tmp;
  const auto c = tmp.path() / "c", full = tmp.path() / "full";
  std::filesystem::create_directories(full);
  std::string log;
  ASSERT_EQ(run(tiny_args(dir, c) + " --iterations 3", &log), 0) << log;
  const auto before = params_of(c / "checkpoint.safetensors");
  // Inside the namespace: mount, copy the run in, resume, copy the outcome out (the mount
  // disappears with the namespace).
  const std::string script = "mount -t tmpfs -o size=100k tmpfs " + full.string() + " && cp -a " +
                             c.string() + "/. " + full.string() + "/ && { " + ERD_BINARY + " " +
                             tiny_args(dir, full) + " --iterations 6 --resume; s=$?; cp " +
                             full.string() + "/checkpoint.safetensors " + tmp.path().string() +
                             "/after.safetensors; ls -a " + full.string() + " > " +
                             tmp.path().string() + "/listing; exit $s; }";
  std::string text;
  EXPECT_EQ(shell("unshare -rm bash -c '" + script + "'", &text), 1) << text;
  EXPECT_NE(text.find("checkpoint.safetensors: write failed: No space left on device"),
            std::string::npos)
      << text;
  EXPECT_EQ(params_of(tmp.path() / "after.safetensors"), before);
  std::ifstream listing(tmp.path() / "listing");
  for (std::string name; std::getline(listing, name);)
    EXPECT_FALSE(name.starts_with(".checkpoint")) << name;
}

// No permission: the run folder is not writable by the user running erd (as root, erd runs as
// nobody through setpriv, since root writes anywhere). The resumed run must fail naming the
// file it could not create and leave the checkpoint as it was.
TEST(CliTrain, AnUnwritableRunFolderFailsCleanlyOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const auto c = tmp.path() / "c";
  std::string log;
  ASSERT_EQ(run(tiny_args(dir, c) + " --iterations 3", &log), 0) << log;
  const auto before = params_of(c / "checkpoint.safetensors");
  namespace fs = std::filesystem;
  std::string as_user;
  if (::geteuid() == 0) {
    if (shell("setpriv --reuid=65534 --regid=65534 --clear-groups test -r " + dir.string()) != 0)
      GTEST_SKIP() << "nobody (setpriv) cannot read the data set";
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
    fs::permissions(tmp.path(), fs::perms::owner_all | fs::perms::group_read |
                                    fs::perms::group_exec | fs::perms::others_read |
                                    fs::perms::others_exec);
  } else {
    fs::permissions(c, fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
  }
  std::string text;
  const int status =
      shell(as_user + ERD_BINARY + " " + tiny_args(dir, c) + " --iterations 6 --resume", &text);
  fs::permissions(c, fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(status, 1) << text;
  EXPECT_NE(text.find("cannot create: Permission denied"), std::string::npos) << text;
  EXPECT_EQ(params_of(c / "checkpoint.safetensors"), before);
}

TEST(CliTrain, CrbmTrainsResumesAndEvaluatesOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string common =
      " -q --model crbm --crbm-hidden 8 --actions walking --data " + dir.string() + " --out ";
  const auto a = tmp.path() / "a", b = tmp.path() / "b";
  std::string log;
  ASSERT_EQ(run("train" + common + a.string() + " --epochs 2", &log), 0) << log;
  ASSERT_EQ(run("train" + common + b.string() + " --epochs 1", &log), 0) << log;
  ASSERT_EQ(run("train" + common + b.string() + " --epochs 2 --resume", &log), 0) << log;
  EXPECT_EQ(params_of(a / "checkpoint.safetensors"), params_of(b / "checkpoint.safetensors"));
  const std::string model = (a / "checkpoint.safetensors").string();
  ASSERT_EQ(
      run("eval -q --format csv --actions walking --data " + dir.string() + " --model " + model,
          &log),
      0)
      << log;
  EXPECT_NE(log.find("crbm (" + model + "),walking,ok,"), std::string::npos) << log;
  // The file records its training actions: eval names the evaluated ones it never saw.
  ASSERT_EQ(
      run("eval -q --actions walking,eating --data " + dir.string() + " --model " + model, &log), 0)
      << log;
  EXPECT_NE(log.find("crbm (" + model + ") was trained on walking only; its rows of eating,"),
            std::string::npos)
      << log;
}

// A position MLP (--mlp-space positions): its loss is in metres, erd eval scores its positions
// in MPJPE, a resume cannot change its space, and predict writes its angles as BVH.
TEST(CliTrain, PositionMlpTrainsScoresAndWritesBvhOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string common =
      " -q --model mlp --mlp-space positions --mlp-blocks 3 --batch 16 --actions walking "
      "--checkpoint-every 2 --validate-every 0 --data " +
      dir.string() + " --out ";
  const auto a = tmp.path() / "a";
  const std::string model = (a / "checkpoint.safetensors").string();
  std::string log;
  ASSERT_EQ(run("--threads 1 train" + common + a.string() + " --iterations 4", &log), 0) << log;
  const std::string csv = erd::testing::read_text(a / "log.csv");
  // Walking's joints move tens of mm in 0.4 s: a loss in metres, not in mm or radians.
  const std::string row = csv.substr(csv.find('\n') + 1);  // iteration 1
  const double loss = std::stod(row.substr(row.find(',') + 1));
  EXPECT_GT(loss, 0.005);
  EXPECT_LT(loss, 0.5);
  // A resume continues the saved space; asking for another is refused.
  const std::string angles = " -q --model mlp --mlp-space expmap" +
                             common.substr(common.find("positions") + 9) + a.string();
  EXPECT_EQ(run("--threads 1 train" + angles + " --iterations 6 --resume", &log), 2)
      << "another space is refused on resume: " << log;
  EXPECT_NE(log.find("--mlp-space"), std::string::npos) << log;
  const std::string unsaid = " -q --model mlp" + common.substr(common.find("positions") + 9);
  ASSERT_EQ(run("--threads 1 train" + unsaid + a.string() + " --iterations 6 --resume", &log), 0)
      << log;
  ASSERT_EQ(run("eval -q --format csv --metric mpjpe --actions walking --data " + dir.string() +
                    " --model " + model,
                &log),
            0)
      << log;
  EXPECT_NE(log.find("mlp (" + model + "),walking,ok,"), std::string::npos) << log;
  const std::string bvh = (tmp.path() / "p.bvh").string();
  ASSERT_EQ(run("predict -q --action walking --frames 30 --data " + dir.string() + " --model " +
                    model + " --out " + bvh,
                &log),
            0)
      << log;
  EXPECT_EQ(io::read_bvh(bvh).frames, 30);
}

TEST(CliTrain, MlpTrainsResumesExportsAndPredictsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string common =
      " -q --model mlp --mlp-blocks 3 --batch 16 --actions walking "
      "--checkpoint-every 2 --validate-every 0 --data " +
      dir.string() + " --out ";
  const auto a = tmp.path() / "a", b = tmp.path() / "b";
  std::string log;
  ASSERT_EQ(run("--threads 1 train" + common + a.string() + " --iterations 5", &log), 0) << log;
  ASSERT_EQ(run("--threads 1 train" + common + b.string() + " --iterations 3", &log), 0) << log;
  ASSERT_EQ(run("--threads 1 train" + common + b.string() + " --iterations 5 --resume", &log), 0)
      << log;
  EXPECT_EQ(params_of(a / "checkpoint.safetensors"), params_of(b / "checkpoint.safetensors"));
  EXPECT_EQ(run("--threads 1 train" + common + b.string() + " --iterations 6 --resume --mlp-no-dct",
                &log),
            2)
      << "a changed recipe is refused: " << log;
  const std::string half = (tmp.path() / "mlp16.safetensors").string();
  ASSERT_EQ(
      run("export -q --half --model " + (a / "checkpoint.safetensors").string() + " --out " + half,
          &log),
      0)
      << log;
  ASSERT_EQ(
      run("eval -q --format csv --actions walking --data " + dir.string() + " --model " + half,
          &log),
      0)
      << log;
  EXPECT_NE(log.find("mlp (" + half + "),walking,ok,"), std::string::npos) << log;
  const std::string bvh = (tmp.path() / "p.bvh").string();
  ASSERT_EQ(run("predict -q --action walking --frames 30 --data " + dir.string() + " --model " +
                    half + " --out " + bvh,
                &log),
            0)
      << log;
  EXPECT_EQ(io::read_bvh(bvh).frames, 30);

  // An ensemble of a and b (the same parameters: b is a resumed) predicts exactly what a
  // does; with c (another seed) it predicts something else. Non-MLP members are refused.
  const auto c = tmp.path() / "c";
  ASSERT_EQ(run("--threads 1 train" + common + c.string() + " --iterations 3 --seed 2", &log), 0)
      << log;
  const std::string ab = (tmp.path() / "ab.safetensors").string();
  const std::string ac = (tmp.path() / "ac.safetensors").string();
  const std::string ckpt_a = (a / "checkpoint.safetensors").string();
  ASSERT_EQ(run("export -q --model " + ckpt_a + "," + (b / "checkpoint.safetensors").string() +
                    " --out " + ab,
                &log),
            0)
      << log;
  ASSERT_EQ(run("export -q --half --model " + ckpt_a + "," +
                    (c / "checkpoint.safetensors").string() + " --out " + ac,
                &log),
            0)
      << log;
  const std::string predict =
      "predict -q --action walking --frames 25 --out - --data " + dir.string();
  std::string single, same, mixed;
  ASSERT_EQ(run(predict + " --model " + ckpt_a, &single), 0) << single;
  ASSERT_EQ(run(predict + " --model " + ab, &same), 0) << same;
  ASSERT_EQ(run(predict + " --model " + ac, &mixed), 0) << mixed;
  EXPECT_EQ(same, single);
  EXPECT_NE(mixed, single);
  ASSERT_EQ(run("info --model " + ac, &log), 0) << log;
  EXPECT_NE(log.find("ensemble"), std::string::npos) << log;
  ASSERT_EQ(
      run("eval -q --format md --actions walking --data " + dir.string() + " --model " + ac, &log),
      0)
      << log;
  EXPECT_NE(log.find("mlp (" + ac + ")"), std::string::npos) << log;
  EXPECT_NE(log.find("an ensemble of 2 models"), std::string::npos) << log;
  // An ensemble file among the files gives all its members: ac + b at F16 is a, c, b at F16.
  const std::string ac_b = (tmp.path() / "ac_b.safetensors").string();
  const std::string acb = (tmp.path() / "acb.safetensors").string();
  const std::string ckpt_b = (b / "checkpoint.safetensors").string();
  const std::string ckpt_c = (c / "checkpoint.safetensors").string();
  ASSERT_EQ(run("export -q --half --model " + ac + "," + ckpt_b + " --out " + ac_b, &log), 0)
      << log;
  ASSERT_EQ(
      run("export -q --half --model " + ckpt_a + "," + ckpt_c + "," + ckpt_b + " --out " + acb,
          &log),
      0)
      << log;
  std::string grown, direct;
  ASSERT_EQ(run(predict + " --model " + ac_b, &grown), 0) << grown;
  ASSERT_EQ(run(predict + " --model " + acb, &direct), 0) << direct;
  EXPECT_EQ(grown, direct);
  EXPECT_NE(grown, mixed) << "b's predictions must count";
  ASSERT_EQ(run("eval -q --format md --actions walking --data " + dir.string() + " --model " + ac_b,
                &log),
            0)
      << log;
  EXPECT_NE(log.find("an ensemble of 3 models"), std::string::npos) << log;

  // A fine-tune: --init starts a new run (fresh optimiser, iteration 0) from a model file's
  // parameters, an F16 export included, here with two rollout passes per window. The
  // configuration is the file's (3 blocks, never given here); a conflicting flag and an
  // ensemble are refused, and the run resumes like any other.
  const auto d = tmp.path() / "d";
  const std::string tune =
      "--threads 1 train -q --model mlp --batch 16 --actions walking "
      "--checkpoint-every 1 --validate-every 0 --lr 1e-5 --mlp-rollout 2 "
      "--data " +
      dir.string() + " --init ";
  ASSERT_EQ(run(tune + half + " --iterations 2 --out " + d.string(), &log), 0) << log;
  ASSERT_EQ(run(tune + half + " --iterations 3 --resume --out " + d.string(), &log), 0) << log;
  const io::Safetensors tuned = io::read_safetensors(d / "checkpoint.safetensors");
  const std::string recipe = tuned.meta("erd.train_config").value_or("");
  EXPECT_NE(recipe.find("\"rollout\":2"), std::string::npos) << recipe;
  EXPECT_NE(recipe.find("\"init\":\"" + half + "\""), std::string::npos) << recipe;
  EXPECT_NE(tuned.meta("erd.config").value_or("").find("\"blocks\":3"), std::string::npos);
  EXPECT_NE(params_of(d / "checkpoint.safetensors"), params_of(a / "checkpoint.safetensors"));
  EXPECT_EQ(run(tune + half + " --mlp-blocks 4 --iterations 2 --out " + (tmp.path() / "e").string(),
                &log),
            2)
      << log;
  EXPECT_NE(log.find("--mlp-blocks"), std::string::npos) << log;
  EXPECT_EQ(run(tune + ac + " --iterations 2 --out " + (tmp.path() / "f").string(), &log), 2)
      << "an ensemble is not a starting point: " << log;
}

std::vector<std::vector<double>> f64_tensors_of(const std::filesystem::path& file) {
  std::vector<std::vector<double>> out;
  for (const auto& t : io::read_safetensors(file).tensors) {
    if (t.dtype == io::DType::kF64) out.push_back(t.as_f64());
  }
  return out;
}

TEST(CliTrain, GpdmFitsResumesAndEvaluatesOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  // 12 walking blocks of 10 frames: N = 120, a fraction of a second per outer iteration.
  const std::string common = " -q --model gpdm --gpdm-frames 10 --data " + dir.string() + " --out ";
  const auto a = tmp.path() / "a", b = tmp.path() / "b";
  std::string log;
  ASSERT_EQ(run("--threads 1 train" + common + a.string() + " --gpdm-iterations 3", &log), 0)
      << log;
  ASSERT_EQ(run("--threads 1 train" + common + b.string() + " --gpdm-iterations 1", &log), 0)
      << log;
  ASSERT_EQ(run("--threads 1 train" + common + b.string() + " --gpdm-iterations 3 --resume", &log),
            0)
      << log;
  EXPECT_EQ(f64_tensors_of(a / "checkpoint.safetensors"),
            f64_tensors_of(b / "checkpoint.safetensors"));
  // The balanced GPDM weights the dynamics term: another fit, saved in the file, kept on
  // resume (a different weight is refused).
  const auto c = tmp.path() / "c", d = tmp.path() / "d";
  ASSERT_EQ(
      run("--threads 1 train" + common + c.string() + " --gpdm-iterations 1 --gpdm-balance 18",
          &log),
      0)
      << log;
  ASSERT_EQ(run("--threads 1 train" + common + d.string() + " --gpdm-iterations 1", &log), 0)
      << log;
  EXPECT_NE(
      io::read_safetensors(c / "checkpoint.safetensors").meta("erd.config")->find("\"balance\":18"),
      std::string::npos);
  EXPECT_NE(f64_tensors_of(c / "checkpoint.safetensors"),
            f64_tensors_of(d / "checkpoint.safetensors"));
  EXPECT_NE(run("--threads 1 train" + common + c.string() +
                    " --gpdm-iterations 2 --gpdm-balance 1 --resume",
                &log),
            0);
  EXPECT_NE(log.find("--gpdm-balance"), std::string::npos) << log;
  ASSERT_EQ(run("--threads 1 train" + common + c.string() + " --gpdm-iterations 2 --resume", &log),
            0)
      << log;
  std::ifstream csv(a / "log.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "outer,objective,scg_cycles,seconds");
  const std::string model = (a / "checkpoint.safetensors").string();
  // Its actions come from the names of its training sequences.
  ASSERT_EQ(run("info --model " + model, &log), 0) << log;
  EXPECT_NE(log.find("trained on: walking\n"), std::string::npos) << log;
  for (const char* mode : {"map", "nearest"}) {
    ASSERT_EQ(run("--threads 1 eval -q --format csv --actions walking --gpdm-conditioning " +
                      std::string(mode) + " --data " + dir.string() + " --model " + model,
                  &log),
              0)
        << log;
    EXPECT_NE(log.find(std::string(mode == std::string("map") ? "gpdm (" : "gpdm nearest-frame (") +
                       model + "),walking,ok,"),
              std::string::npos)
        << log;
  }
}

}  // namespace
}  // namespace erd
