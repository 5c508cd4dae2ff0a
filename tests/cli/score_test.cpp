// End-to-end tests of `erd windows` and `erd score`: another program's predictions, made here
// from the prefixes `erd windows` writes (zero-velocity and constant-velocity, computed as the
// baselines compute them), score exactly what `erd eval` prints for those baselines; and
// every malformed predictions file is refused with a message naming what is wrong.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "erd/io/npy.h"
#include "erd/kinematics/forward_kinematics.h"

#include "tests/test_util.h"

namespace erd {
namespace {

using testing::CliRun;
CliRun run(const std::string& args) { return testing::run_erd(args); }

using TinyData = testing::TinyWalkingData;

enum class Baseline { kZeroVelocity, kConstantVelocity };

// What another program would write: from each prefix [W, O, 99], `frames` predicted frames,
// in float32 as baselines/{zero,constant}_velocity.cpp compute them (the velocity step in
// double).
std::vector<io::NpzMember> predict(const std::vector<io::NpzMember>& prefixes, Baseline b,
                                   Index frames = 100) {
  std::vector<io::NpzMember> out;
  for (const auto& p : prefixes) {
    const Index w = p.array.shape[0], o = p.array.shape[1], d = p.array.shape[2];
    std::vector<float> v;
    for (Index i = 0; i < w; ++i) {
      const float* last = p.array.f32.data() + (i * o + o - 1) * d;
      for (Index k = 1; k <= frames; ++k) {
        for (Index j = 0; j < d; ++j) {
          const double velocity =
              b == Baseline::kZeroVelocity ? 0.0 : last[j] - static_cast<double>(last[j - d]);
          v.push_back(static_cast<float>(last[j] + static_cast<double>(k) * velocity));
        }
      }
    }
    out.push_back({p.name, io::NpyArray::from_f32({w, frames, d}, std::move(v))});
  }
  return out;
}

// Writes the prefixes of `windows_flags`, predicts from them, and checks that erd score's CSV
// is erd eval's for the same baseline, byte for byte.
void expect_score_equals_eval(const std::string& data_flag, const std::string& windows_flags,
                              Baseline b, const std::string& model) {
  erd::testing::TempDir tmp;
  const auto prefixes = tmp.path() / "prefixes.npz";
  const CliRun w =
      run("windows " + data_flag + " " + windows_flags + " -q --prefixes " + prefixes.string());
  ASSERT_EQ(w.code, 0) << w.err;
  const auto predictions = tmp.path() / "predictions.npz";
  io::write_npz(predictions, predict(io::read_npz(prefixes), b));
  const std::string common =
      data_flag + " " + windows_flags + " --metric euler,mpjpe --format csv -q";
  const CliRun score =
      run("score " + common + " --predictions " + predictions.string() + " --label " + model);
  const CliRun eval = run("eval " + common + " --model " + model);
  ASSERT_EQ(score.code, 0) << score.err;
  ASSERT_EQ(eval.code, 0) << eval.err;
  EXPECT_NE(score.out.find("," + model + ",walking,ok,"), std::string::npos) << score.out;
  EXPECT_EQ(score.out, eval.out) << windows_flags;
}

TEST(Windows, ListsEveryWindowWithItsFirstObservedAndPredictedFrame) {
  TinyData data;
  const CliRun r = run("windows " + data.flag() + " --actions walking,eating -q");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "action,window,subaction,first_observed,first_predicted");
  int rows = 0;
  while (std::getline(lines, line)) {
    int window = 0, sub = 0;
    long long first_observed = 0, first_predicted = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "walking,%d,%d,%lld,%lld", &window, &sub, &first_observed,
                          &first_predicted),
              4)
        << line;
    EXPECT_EQ(window, rows);
    EXPECT_EQ(sub, rows % 2 + 1) << "srnn8 alternates the sub-actions, 1 first";
    EXPECT_EQ(first_predicted, first_observed + 50);
    EXPECT_GE(first_observed, 16);
    ++rows;
  }
  EXPECT_EQ(rows, 8);
  const CliRun json = run("windows " + data.flag() +
                          " --actions walking,eating --observe 10 "
                          "--format json -q");
  ASSERT_EQ(json.code, 0) << json.err;
  EXPECT_NE(json.out.find("\"observed_frames\": 10"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("{\"action\": \"eating\", \"missing\": [\"S5/eating_1\", "
                          "\"S5/eating_2\"]}"),
            std::string::npos)
      << json.out;
}

TEST(Windows, PrefixesHoldTheObservedFramesOfEveryWindow) {
  TinyData data;
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "p.npz";
  const CliRun r = run("windows " + data.flag() +
                       " --actions walking --protocol all --stride 20 "
                       "--observe 30 -q --prefixes " +
                       path.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<io::NpzMember> m = io::read_npz(path);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].name, "walking");
  const Index listed = std::count(r.out.begin(), r.out.end(), '\n') - 1;
  EXPECT_EQ(m[0].array.shape, (std::vector<Index>{listed, 30, 99}));
  // Window 0 of `all` starts at frame 16, so it predicts from 66 and observes from 36; the data
  // are 0 in dims 0-5 and sin(...) in dims 6, 9, ...
  EXPECT_EQ(r.out.substr(0, r.out.find('\n', r.out.find('\n') + 1)),
            "action,window,subaction,first_observed,first_predicted\nwalking,0,1,36,66");
  EXPECT_EQ(m[0].array.f32[0], 0.0f);
  EXPECT_NE(m[0].array.f32[6], 0.0f);
}

TEST(Score, ZeroVelocityPredictionsScoreExactlyAsErdEvalOnStandardWindows) {
  TinyData data;
  expect_score_equals_eval(data.flag(), "--actions walking --protocol srnn8",
                           Baseline::kZeroVelocity, "zero-velocity");
}

TEST(Score, ConstantVelocityPredictionsScoreExactlyAsErdEvalOnW256AndAll) {
  TinyData data;
  expect_score_equals_eval(data.flag(), "--actions walking --protocol w256",
                           Baseline::kConstantVelocity, "constant-velocity");
  expect_score_equals_eval(data.flag(), "--actions walking --protocol all --stride 7",
                           Baseline::kConstantVelocity, "constant-velocity");
}

TEST(Score, ZeroVelocityPredictionsScoreExactlyAsErdEvalOnReal) {
  ERD_REQUIRE_DATA(dir);
  expect_score_equals_eval("--data " + dir.string(), "--actions all --protocol srnn8",
                           Baseline::kZeroVelocity, "zero-velocity");
}

// Prefixes of the tiny data's srnn8 walking windows, and erd score on a file made from them.
struct BadInput {
  TinyData data;
  erd::testing::TempDir tmp;
  std::vector<io::NpzMember> prefixes;
  BadInput() {
    const auto p = tmp.path() / "p.npz";
    EXPECT_EQ(run("windows " + data.flag() + " --actions walking -q --prefixes " + p.string()).code,
              0);
    prefixes = io::read_npz(p);
  }
  CliRun score(const std::vector<io::NpzMember>& arrays, const std::string& flags = "") {
    const auto p = tmp.path() / "bad.npz";
    io::write_npz(p, arrays);
    return run("score " + data.flag() + " --actions walking -q --predictions " + p.string() + " " +
               flags);
  }
};

::testing::AssertionResult refused(const CliRun& r, const std::string& part) {
  if (r.code != 1) return ::testing::AssertionFailure() << "exit " << r.code << ": " << r.err;
  if (r.err.find(part) == std::string::npos)
    return ::testing::AssertionFailure() << "stderr \"" << r.err << "\" lacks \"" << part << "\"";
  return ::testing::AssertionSuccess();
}

TEST(Score, RefusesAWrongWindowCount) {
  BadInput b;
  auto p = predict(b.prefixes, Baseline::kZeroVelocity);
  p[0].array.shape[0] = 7;
  p[0].array.f32.resize(7 * 100 * 99);
  EXPECT_TRUE(refused(b.score(p),
                      "walking has shape [7, 100, 99]: 7 windows, expected 8 "
                      "(erd windows --protocol srnn8 lists them, in this order)"));
}

TEST(Score, RefusesWrongShapes) {
  BadInput b;
  auto p = predict(b.prefixes, Baseline::kZeroVelocity);
  p[0].array = io::NpyArray::from_f32({8, 100, 98}, std::vector<float>(8 * 100 * 98));
  EXPECT_TRUE(
      refused(b.score(p), "walking has shape [8, 100, 98]: 98 values a frame, expected 99"));
  p[0].array = io::NpyArray::from_f32({8 * 100 * 99}, std::vector<float>(8 * 100 * 99));
  EXPECT_TRUE(refused(b.score(p),
                      "walking has shape [79200]; expected [8, F, 99] (exp maps) with F from "
                      "25 to 100 predicted frames"));
  EXPECT_TRUE(refused(b.score(predict(b.prefixes, Baseline::kZeroVelocity, 10)),
                      "walking has shape [8, 10, 99]: 10 frames a window, expected from 25"));
  // 10 frames are enough for horizons up to 400 ms, except for the Table 1 readings of walking.
  EXPECT_TRUE(
      refused(b.score(predict(b.prefixes, Baseline::kZeroVelocity, 10), "--horizons 80,400"),
              "expected from 14"));
  const CliRun ok =
      b.score(predict(b.prefixes, Baseline::kZeroVelocity, 10), "--horizons 80,400 --metric mpjpe");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

// 3-D positions, as a position model of the literature writes them: zero-velocity's, the
// last observed frame's joints by our forward kinematics (root zeroed), score what erd eval
// prints for zero-velocity in both MPJPE forms, to float32's rounding of the positions.
TEST(Score, PositionPredictionsScoreAsErdEvalScoresTheSameMotion) {
  BadInput b;
  const kinematics::Skeleton& skeleton = kinematics::h36m_skeleton();
  std::vector<io::NpzMember> positions;
  for (const auto& p : b.prefixes) {
    const Index w = p.array.shape[0], o = p.array.shape[1], d = p.array.shape[2];
    std::vector<float> v;
    for (Index i = 0; i < w; ++i) {
      const std::span<const float> last(p.array.f32.data() + (i * o + o - 1) * d,
                                        static_cast<std::size_t>(d));
      const auto joints = kinematics::joint_positions_root_relative(skeleton, last);
      for (Index t = 0; t < 100; ++t)
        for (const auto& j : joints)
          for (int k = 0; k < 3; ++k) v.push_back(static_cast<float>(j[k]));
    }
    positions.push_back({p.name, io::NpyArray::from_f32({w, 100, 32, 3}, std::move(v))});
  }
  const CliRun score =
      b.score(positions, "--metric mpjpe,mpjpe22 --format csv --label zero-velocity");
  ASSERT_EQ(score.code, 0) << score.err;
  const CliRun eval = run("eval " + b.data.flag() +
                          " --actions walking -q --metric mpjpe,mpjpe22 --format csv --model "
                          "zero-velocity");
  ASSERT_EQ(eval.code, 0) << eval.err;
  auto cells = [](const std::string& csv) {
    std::vector<std::string> out;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) out.push_back(cell);
    }
    return out;
  };
  const auto got = cells(score.out), want = cells(eval.out);
  ASSERT_EQ(got.size(), want.size()) << score.out << eval.out;
  int numbers = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    char* end = nullptr;
    const double w = std::strtod(want[i].c_str(), &end);
    if (end != want[i].c_str() + want[i].size() || want[i].empty()) {
      EXPECT_EQ(got[i], want[i]);
    } else {
      EXPECT_NEAR(std::stod(got[i]), w, 1e-3) << "cell " << i;
      ++numbers;
    }
  }
  EXPECT_GT(numbers, 12);
  // Positions have no angles; shapes and kinds are checked as for exp maps.
  const CliRun euler = b.score(positions);
  EXPECT_EQ(euler.code, 2) << euler.err;
  EXPECT_NE(euler.err.find("3-D positions have no joint angles to score"), std::string::npos);
  auto bad = positions;
  bad[0].array.shape = {8, 100, 31, 3};
  bad[0].array.f32.resize(8 * 100 * 31 * 3);
  EXPECT_TRUE(refused(b.score(bad, "--metric mpjpe"), "expected [8, F, 32, 3] (positions, mm)"));
}

TEST(Score, RefusesNanNamingTheWindowAndFrame) {
  BadInput b;
  auto p = predict(b.prefixes, Baseline::kZeroVelocity);
  p[0].array.f32[(3 * 100 + 17) * 99 + 42] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(refused(b.score(p), "walking window 3 (sub-action 2, first predicted frame "));
  EXPECT_TRUE(refused(b.score(p), "), frame 17 (720 ms), value 42: nan; expected finite"));
}

TEST(Score, RefusesMissingAndUnknownActions) {
  BadInput b;
  const auto p = predict(b.prefixes, Baseline::kZeroVelocity);
  EXPECT_TRUE(refused(b.score({{"eating", p[0].array}}),
                      "no array named walking; expected one per scored action (walking), each "
                      "[8, F, 99]"));
  EXPECT_TRUE(refused(b.score({p[0], {"walkng", p[0].array}}),
                      "array 'walkng' is not named after a Human3.6M action"));
  // An array of an action that is not scored is left out, and the report says so.
  const CliRun extra = b.score({p[0], {"eating", p[0].array}}, "--format md");
  ASSERT_EQ(extra.code, 0) << extra.err;
  EXPECT_NE(extra.out.find("also holds eating, not scored"), std::string::npos) << extra.out;
}

TEST(Score, RefusesFilesThatAreNotNpz) {
  BadInput b;
  const auto p = b.tmp.path() / "text.npz";
  erd::testing::write_text(p, "action,window,subaction,first_observed,first_predicted\n");
  const CliRun r = run("score " + b.data.flag() + " -q --predictions " + p.string());
  EXPECT_TRUE(refused(r, "text.npz: no zip end-of-central-directory record"));
  const CliRun absent = run("score " + b.data.flag() + " -q --predictions /nonexistent.npz");
  EXPECT_TRUE(refused(absent, "/nonexistent.npz: no such file"));
}

}  // namespace
}  // namespace erd
