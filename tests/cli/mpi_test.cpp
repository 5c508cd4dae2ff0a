// Data-parallel training and evaluation over MPI (core/dist.h, train/data_parallel.h): the
// same global batch and seed give the same training with 1, 2 or 3 ranks up to the order of
// float sums, a run resumes with another rank count, and a sharded evaluation prints exactly
// what one process prints. Skipped when erd is built without MPI.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "erd/core/dist.h"
#include "erd/io/safetensors.h"

#include "tests/test_util.h"

namespace erd {
namespace {

int run(const std::string& cmd, std::string* out) {
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  out->clear();
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out->append(buf.data(), n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string mpirun(int ranks) {
#ifdef ERD_MPIEXEC
  // Root is refused by Open MPI unless both variables say it is meant (CI runs as root).
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + std::string(ERD_MPIEXEC) +
         " -np " + std::to_string(ranks) + " --oversubscribe " + ERD_BINARY;
#else
  (void)ranks;
  return "";
#endif
}

// (loss, gradient norm) per logged iteration.
std::vector<std::pair<double, double>> losses(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  std::vector<std::pair<double, double>> out;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string it, loss, norm;
    std::getline(cells, it, ',');
    std::getline(cells, loss, ',');
    std::getline(cells, norm, ',');
    out.emplace_back(std::stod(loss), std::stod(norm));
  }
  return out;
}

double max_param_difference(const std::filesystem::path& a, const std::filesystem::path& b) {
  const io::Safetensors x = io::read_safetensors(a), y = io::read_safetensors(b);
  double worst = 0.0;
  for (const auto& t : x.tensors) {
    if (t.dtype != io::DType::kF32) continue;
    const auto u = t.as_f32(), v = y.at(t.name).as_f32();
    for (std::size_t i = 0; i < u.size(); ++i)
      worst = std::max(worst, static_cast<double>(std::abs(u[i] - v[i])));
  }
  return worst;
}

// param_tolerance: SGD keeps the float-sum differences at rounding level; Adam divides by
// sqrt(v), which can turn them into a fraction of one step (lr) for gradients near zero.
void expect_same_training(const std::filesystem::path& a, const std::filesystem::path& b,
                          double param_tolerance = 1e-5) {
  const auto la = losses(a / "log.csv"), lb = losses(b / "log.csv");
  ASSERT_EQ(la.size(), lb.size());
  ASSERT_FALSE(la.empty());
  for (std::size_t i = 0; i < la.size(); ++i) {
    EXPECT_NEAR(la[i].first, lb[i].first, 1e-4 * std::abs(la[i].first)) << "step " << i + 1;
    EXPECT_NEAR(la[i].second, lb[i].second, 1e-4 * std::abs(la[i].second)) << "step " << i + 1;
  }
  EXPECT_LT(max_param_difference(a / "checkpoint.safetensors", b / "checkpoint.safetensors"),
            param_tolerance);
}

class MpiTraining : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!dist::built_with_mpi()) GTEST_SKIP() << "erd is built without MPI";
  }
};

TEST_F(MpiTraining, OneTwoAndThreeRanksTrainTheSameErdAndResumeAcrossCountsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string args =
      " --threads 1 train -q --model erd --encoder 16r,16 --lstm 16,16 --decoder 16r,8r "
      "--batch 8 --seq 30 --stride 50 --checkpoint-every 3 --validate-every 0 --noise 0:0.1 "
      "--seed 5 --actions walking --data " +
      dir.string() + " --out ";
  std::string log;
  const auto one = tmp.path() / "one", two = tmp.path() / "two", three = tmp.path() / "three",
             resumed = tmp.path() / "resumed";
  ASSERT_EQ(run(mpirun(1) + args + one.string() + " --iterations 6", &log), 0) << log;
  ASSERT_EQ(run(mpirun(2) + args + two.string() + " --iterations 6", &log), 0) << log;
  ASSERT_EQ(run(mpirun(3) + args + three.string() + " --iterations 6", &log), 0) << log;
  expect_same_training(one, two);
  expect_same_training(one, three);
  // Three steps on two ranks, the rest as a single process.
  ASSERT_EQ(run(mpirun(2) + args + resumed.string() + " --iterations 3", &log), 0) << log;
  ASSERT_EQ(
      run(std::string(ERD_BINARY) + args + resumed.string() + " --iterations 6 --resume", &log), 0)
      << log;
  expect_same_training(one, resumed);
}

// Every rank validates (the windows are shared among them) and stops at the same iteration:
// validation under MPI used to run on rank 0 alone, which would wait forever in the sum.
TEST_F(MpiTraining, TwoRanksValidateAndStopEarlyAsOneProcessDoesOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string args =
      " --threads 1 train -q --model erd --encoder 16r,16 --lstm 16,16 --decoder 16r,8r "
      "--batch 8 --seq 30 --stride 50 --checkpoint-every 3 --validate-every 3 --holdout 150 "
      "--patience 3 --lr 0.05 --noise 0:0.1 --seed 5 --actions walking --iterations 30 --data " +
      dir.string() + " --out ";
  std::string log;
  const auto one = tmp.path() / "one", two = tmp.path() / "two";
  ASSERT_EQ(run(mpirun(1) + args + one.string(), &log), 0) << log;
  ASSERT_EQ(run(mpirun(2) + args + two.string(), &log), 0) << log;
  expect_same_training(one, two);
  const auto rows = [](const std::filesystem::path& p) {
    const std::string t = erd::testing::read_text(p / "holdout.csv");
    return std::count(t.begin(), t.end(), '\n');
  };
  EXPECT_EQ(rows(one), rows(two));
  EXPECT_TRUE(std::filesystem::exists(two / "best.safetensors"));
  // The MLP validates on every rank too, on held-out subject 9 by default and on the test
  // subject when asked.
  const std::string mlp =
      " --threads 1 train -q --model mlp --mlp-blocks 3 --batch 16 "
      "--actions walking --checkpoint-every 2 --validate-every 2 "
      "--iterations 4 --data " +
      dir.string() + " --out ";
  ASSERT_EQ(run(mpirun(2) + mlp + (tmp.path() / "mlp").string(), &log), 0) << log;
  const std::string v = erd::testing::read_text(tmp.path() / "mlp" / "holdout.csv");
  EXPECT_EQ(std::count(v.begin(), v.end(), '\n'), 3) << v;  // the header, 2 and 4
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "mlp" / "best.safetensors"));
  ASSERT_EQ(run(mpirun(2) + " --threads 1 train -q --validate-on test" + mlp.substr(21) +
                    (tmp.path() / "mlp-test").string(),
                &log),
            0)
      << log;
  const std::string t = erd::testing::read_text(tmp.path() / "mlp-test" / "test.csv");
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 3) << t;
}

TEST_F(MpiTraining, TwoRanksTrainTheSameErdFromAStoreEachReadingItsShare) {
  erd::testing::TempDir tmp;
  for (int i = 0; i < 12; ++i)
    erd::testing::write_text(tmp.path() / ("in/take_" + std::to_string(i) + ".bvh"),
                             erd::testing::synthetic_bvh_text(120, 0.4 * i));
  std::string log;
  ASSERT_EQ(run(std::string(ERD_BINARY) + " -q dataset --in " + (tmp.path() / "in").string() +
                    " --out " + (tmp.path() / "store").string(),
                &log),
            0)
      << log;
  const std::string args =
      " --threads 1 train -q --model erd --encoder 16r --lstm 16 --decoder 16r --batch 6 "
      "--seq 30 --stride 20 --checkpoint-every 5 --validate-every 0 --iterations 5 --store " +
      (tmp.path() / "store").string() + " --out ";
  ASSERT_EQ(run(mpirun(1) + args + (tmp.path() / "a").string(), &log), 0) << log;
  ASSERT_EQ(run(mpirun(2) + args + (tmp.path() / "b").string(), &log), 0) << log;
  expect_same_training(tmp.path() / "a", tmp.path() / "b");
}

TEST_F(MpiTraining, TwoRanksTrainTheSameMlpOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  const std::string args =
      " --threads 1 train -q --model mlp --mlp-blocks 3 --batch 16 --actions walking "
      "--checkpoint-every 2 --validate-every 0 --iterations 4 --data " +
      dir.string() + " --out ";
  std::string log;
  ASSERT_EQ(run(mpirun(1) + args + (tmp.path() / "a").string(), &log), 0) << log;
  ASSERT_EQ(run(mpirun(2) + args + (tmp.path() / "b").string(), &log), 0) << log;
  expect_same_training(tmp.path() / "a", tmp.path() / "b", 2e-4);  // lr 3e-4
}

TEST_F(MpiTraining, ShardedEvaluationPrintsWhatOneProcessPrintsOnRealData) {
  ERD_REQUIRE_DATA(dir);
  erd::testing::TempDir tmp;
  // A tiny CRBM as the stochastic model: its samples are keyed by the window, not the order.
  std::string log;
  ASSERT_EQ(run(std::string(ERD_BINARY) +
                    " train -q --model crbm --crbm-hidden 8 --epochs 1 "
                    "--actions walking --data " +
                    dir.string() + " --out " + (tmp.path() / "crbm").string(),
                &log),
            0)
      << log;
  // A tiny ERD: networks predict kEvalBatch windows at a time, and ranks get whole groups.
  ASSERT_EQ(run(std::string(ERD_BINARY) +
                    " --threads 1 train -q --model erd --encoder 16r --lstm 16 --decoder 16r "
                    "--batch 4 --seq 30 --iterations 2 --validate-every 0 --actions walking "
                    "--data " +
                    dir.string() + " --out " + (tmp.path() / "erd").string(),
                &log),
            0)
      << log;
  const std::string args =
      " --threads 1 eval -q --actions walking,eating --protocol srnn8,w256 "
      "--metric euler,mpjpe --format csv --data " +
      dir.string() + " --model zero-velocity,6-gram," +
      (tmp.path() / "crbm" / "checkpoint.safetensors").string() + "," +
      (tmp.path() / "erd" / "checkpoint.safetensors").string();
  std::string one, two;
  ASSERT_EQ(run(mpirun(1) + args, &one), 0) << one;
  ASSERT_EQ(run(mpirun(2) + args, &two), 0) << two;
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("w256,10,mpjpe,crbm"), std::string::npos) << one;
  EXPECT_NE(one.find("w256,10,mpjpe,erd"), std::string::npos) << one;
  // The per-joint split sums over windows scored on different ranks: the same bits too.
  const std::string joints =
      " --threads 1 eval -q --actions walking --protocol w256 --per-joint "
      "--format csv --data " +
      dir.string() + " --model zero-velocity," +
      (tmp.path() / "erd" / "checkpoint.safetensors").string();
  ASSERT_EQ(run(mpirun(1) + joints, &one), 0) << one;
  ASSERT_EQ(run(mpirun(3) + joints, &two), 0) << two;
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("erd"), std::string::npos) << one;
}

}  // namespace
}  // namespace erd
