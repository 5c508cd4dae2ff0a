// End-to-end tests of `erd dataset` and `erd train --store`: a corpus of thousands of small
// BVH files is indexed once and trained on lazily, and the peak memory of both commands does
// not grow with the corpus (issue: data sets larger than memory).
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "tests/test_util.h"

namespace erd {
namespace {

struct Child {
  int exit_code = -1;
  long peak_kb = 0;  // the child's own maximum resident set
};

// Runs erd with `args` (stdout and stderr to /dev/null) and returns its exit code and peak
// RSS from wait4. Under AddressSanitizer the quarantine of freed memory would itself grow
// with the number of files parsed, so it is made small for the child.
Child run_erd(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::string asan = "quarantine_size_mb=1:thread_local_quarantine_size_kb=64";
    if (const char* old = std::getenv("ASAN_OPTIONS"); old && *old)
      asan = std::string(old) + ":" + asan;
    ::setenv("ASAN_OPTIONS", asan.c_str(), 1);
    std::vector<char*> argv;
    std::string bin = ERD_BINARY;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (std::freopen("/dev/null", "w", stdout) == nullptr ||
        std::freopen("/dev/null", "w", stderr) == nullptr)
      ::_exit(126);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  Child c;
  int status = 0;
  struct rusage usage {};
  if (::wait4(pid, &status, 0, &usage) != pid) return c;
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  c.peak_kb = usage.ru_maxrss;
  return c;
}

// `files` BVH files of 200 frames at 30 fps (24 dims, 19.2 KB of frames each), in folders
// of 100; a tenth are held out.
void write_corpus(const std::filesystem::path& dir, int files) {
  std::vector<std::string> texts;
  for (int v = 0; v < 10; ++v) texts.push_back(erd::testing::synthetic_bvh_text(200, 0.3 * v));
  for (int i = 0; i < files; ++i) {
    const std::string name = "f" + std::to_string(i / 100) + "/take_" + std::to_string(i) +
                             (i % 10 == 0 ? "_test" : "") + ".bvh";
    erd::testing::write_text(dir / name, texts[static_cast<std::size_t>(i % 10)]);
  }
}

Child make_and_train(const std::filesystem::path& root, int files, Child* train) {
  write_corpus(root / "in", files);
  const Child made = run_erd({"dataset", "--in", (root / "in").string(), "--out",
                              (root / "store").string(), "--test", "*_test.bvh"});
  *train = run_erd({"--threads",
                    "1",
                    "train",
                    "-q",
                    "--model",
                    "erd",
                    "--store",
                    (root / "store").string(),
                    "--encoder",
                    "16r",
                    "--lstm",
                    "16",
                    "--decoder",
                    "16r",
                    "--batch",
                    "32",
                    "--seq",
                    "50",
                    "--iterations",
                    "20",
                    "--validate-every",
                    "0",
                    "--checkpoint-every",
                    "20",
                    "--out",
                    (root / "run").string()});
  return made;
}

TEST(CliDataset, MemoryStaysBoundedAsTheCorpusGrowsTenfold) {
  erd::testing::TempDir small_dir, large_dir;
  Child small_train, large_train;
  const Child small = make_and_train(small_dir.path(), 300, &small_train);
  const Child large = make_and_train(large_dir.path(), 3000, &large_train);
  ASSERT_EQ(small.exit_code, 0);
  ASSERT_EQ(large.exit_code, 0);
  ASSERT_EQ(small_train.exit_code, 0);
  ASSERT_EQ(large_train.exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(large_dir.path() / "run/checkpoint.safetensors"));
  // The large corpus holds 2700 more files, 52 MB more frames (and as many again once
  // normalised, were they held in memory). Indexing and training may grow by the index
  // (a name and a few numbers per file) and the window list, not by the frames.
  const std::uintmax_t extra_frames_kb =
      (std::filesystem::file_size(large_dir.path() / "store/frames.f32") -
       std::filesystem::file_size(small_dir.path() / "store/frames.f32")) /
      1024;
  EXPECT_GT(extra_frames_kb, 45000u);
  const long bound_kb = static_cast<long>(extra_frames_kb / 4);
  std::cout << "peak RSS, 300 / 3000 files: erd dataset " << small.peak_kb << " / " << large.peak_kb
            << " KB, erd train --store " << small_train.peak_kb << " / " << large_train.peak_kb
            << " KB; frames added " << extra_frames_kb << " KB\n";
  EXPECT_LT(large.peak_kb - small.peak_kb, bound_kb)
      << "erd dataset: " << small.peak_kb << " KB for 300 files, " << large.peak_kb
      << " KB for 3000";
  EXPECT_LT(large_train.peak_kb - small_train.peak_kb, bound_kb)
      << "erd train --store: " << small_train.peak_kb << " KB for 300 files, "
      << large_train.peak_kb << " KB for 3000";
}

// The whole path a user of their own BVH data takes: dataset, train, eval on the held-out
// files, predict from a BVH file into BVH of the same skeleton.
TEST(CliDataset, TrainEvalAndPredictOnABvhFolder) {
  erd::testing::TempDir tmp;
  for (int i = 0; i < 6; ++i) {
    erd::testing::write_text(tmp.path() / ("in/take_" + std::to_string(i) + ".bvh"),
                             erd::testing::synthetic_bvh_text(240, 0.5 * i));
  }
  const std::string erd = ERD_BINARY;
  const std::string store = (tmp.path() / "store").string(), run = (tmp.path() / "run").string();
  std::string log;
  ASSERT_EQ(erd::testing::run_command(erd + " dataset --in " + (tmp.path() / "in").string() +
                                          " --out " + store + " --fps 25 --test 'take_5.bvh'",
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("5 training files (1000 frames), 1 held out (200 frames), 24 dims at 25 fps"),
            std::string::npos)
      << log;
  ASSERT_EQ(erd::testing::run_command(
                erd + " --threads 1 train -q --model erd --store " + store +
                    " --encoder 16r --lstm 16 --decoder 16r --batch 4 --seq 40 --iterations 6 "
                    "--checkpoint-every 3 --validate-every 3 --out " +
                    run,
                &log),
            0)
      << log;
  // Validation ran on the held-out stream.
  EXPECT_NE(erd::testing::read_text(tmp.path() / "run/validation.csv").find("6,take_5,"),
            std::string::npos);
  const std::string model = run + "/checkpoint.safetensors";
  ASSERT_EQ(erd::testing::run_command(erd + " -q eval --format csv --stride 25 --store " + store +
                                          " --model " + model + ",zero-velocity",
                                      &log),
            0)
      << log;
  EXPECT_NE(log.find("take_5"), std::string::npos) << log;
  EXPECT_NE(erd::testing::run_command(erd + " -q eval --store " + store + " --model 6-gram", &log),
            0);
  EXPECT_NE(log.find("cannot run on a --store"), std::string::npos) << log;
  const auto out = tmp.path() / "pred.bvh";
  ASSERT_EQ(erd::testing::run_command(erd + " -q predict --model " + model + " --input " +
                                          (tmp.path() / "in/take_5.bvh").string() +
                                          " --frames 30 --out " + out.string(),
                                      &log),
            0)
      << log;
  const std::string bvh = erd::testing::read_text(out);
  EXPECT_NE(bvh.find("JOINT Spine"), std::string::npos);
  EXPECT_NE(bvh.find("JOINT RightLeg"), std::string::npos);
  EXPECT_NE(bvh.find("Frames: 30"), std::string::npos);
  EXPECT_NE(bvh.find("Frame Time: 0.04"), std::string::npos);
  // And it can be looked at: the input and the prediction, one filmstrip row each.
  const auto png = tmp.path() / "pred.png";
  ASSERT_EQ(
      erd::testing::run_command(
          erd + " -q render --motion " + (tmp.path() / "in/take_5.bvh").string() + " --motion " +
              out.string() + " --every 5 --count 4 --size 64 --out " + png.string(),
          &log),
      0)
      << log;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

}  // namespace
}  // namespace erd
