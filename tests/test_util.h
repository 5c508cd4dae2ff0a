// Helpers shared by the tests: finding the real data set (or skipping), temporary folders
// and synthetic Human3.6M-format files with known content.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "erd/core/error.h"
#include "erd/core/frames.h"

namespace erd::testing {

// n values drawn uniformly from [-scale, scale] by std::mt19937(seed): fixed test inputs.
inline std::vector<float> random_floats(std::size_t n, unsigned seed, float scale = 1.0f) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(-scale, scale);
  std::vector<float> v(n);
  for (auto& x : v) x = u(gen);
  return v;
}

// The data set the way the CLI finds it: $ERD_DATA, else ../shared/data/h3.6m/dataset.
inline std::optional<std::filesystem::path> real_data_dir() {
  if (const char* env = std::getenv("ERD_DATA"); env && *env) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  const std::filesystem::path def =
      std::filesystem::path(ERD_SOURCE_DIR) / "../shared/data/h3.6m/dataset";
  if (std::filesystem::is_directory(def)) return def;
  return std::nullopt;
}

#define ERD_REQUIRE_DATA(var)                                                                \
  const auto var##_opt = ::erd::testing::real_data_dir();                                    \
  if (!var##_opt) GTEST_SKIP() << "Human3.6M not found: set ERD_DATA to the exp-map folder"; \
  const std::filesystem::path var = *var##_opt

// A fresh, empty directory under the system temp folder, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;  // only names the folder; nothing computed depends on it
    path_ = std::filesystem::temp_directory_path() /
            ("erd-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Runs a shell command; its stdout and stderr together into *out; the exit code.
inline int run_command(const std::string& command, std::string* out) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n = 0;
  out->clear();
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out->append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A raw 50 fps H3.6M-like sequence: 99 dims, a smooth periodic motion in the dims the
// real data use, exactly 0 elsewhere, written with 7 decimals as in the release.
inline std::string synthetic_h36m_text(Index frames, double phase) {
  std::string out;
  char buf[32];
  for (Index t = 0; t < frames; ++t) {
    for (Index d = 0; d < 99; ++d) {
      double v = 0.0;
      if (d >= 6 && d % 3 == 0)
        v = 0.3 * std::sin(0.05 * static_cast<double>(t) * (1.0 + 0.01 * d) + phase + d);
      std::snprintf(buf, sizeof buf, "%.7f", v);
      out += buf;
      out += d == 98 ? '\n' : ',';
    }
  }
  return out;
}

// A small BVH file: Hips (6 channels) with Spine, LeftLeg and RightLeg (3 each, End Sites),
// 7 nodes, so 3 + 3 * 7 = 24 dims in the motion representation; a smooth walk-like motion
// and a root moving along x. `joint` renames the spine (to make a different skeleton).
inline std::string synthetic_bvh_text(Index frames, double phase, double frame_time = 1.0 / 30.0,
                                      const std::string& joint = "Spine") {
  std::string out =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT " +
      joint +
      "\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 10 0\n\t\t}\n\t}\n"
      "\tJOINT LeftLeg\n\t{\n\t\tOFFSET 3 0 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -15 0\n\t\t}\n\t}\n"
      "\tJOINT RightLeg\n\t{\n\t\tOFFSET -3 0 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -15 0\n\t\t}\n\t}\n}\nMOTION\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "Frames: %lld\nFrame Time: %.7f\n", static_cast<long long>(frames),
                frame_time);
  out += buf;
  for (Index t = 0; t < frames; ++t) {
    const double u = 0.15 * static_cast<double>(t) + phase;
    const double v[15] = {0.5 * static_cast<double>(t),
                          20.0 + std::sin(2 * u),
                          0.0,
                          2.0 * std::sin(u),
                          1.0,
                          5.0 * std::cos(u),
                          3.0 * std::sin(u + 1),
                          4.0,
                          0.0,
                          30.0 * std::sin(u),
                          0.0,
                          2.0 * std::cos(u),
                          -30.0 * std::sin(u),
                          0.0,
                          -2.0 * std::cos(u)};
    for (int k = 0; k < 15; ++k) {
      std::snprintf(buf, sizeof buf, "%.4f%c", v[k], k == 14 ? '\n' : ' ');
      out += buf;
    }
  }
  return out;
}

// Passes when `f` throws an erd::Error of `kind` whose message contains `part`.
template <typename F>
::testing::AssertionResult throws_error(F&& f, ErrorKind kind, std::string_view part) {
  try {
    f();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (e.kind() != kind) {
      return ::testing::AssertionFailure() << "threw " << error_kind_name(e.kind()) << ", expected "
                                           << error_kind_name(kind) << ": " << what;
    }
    if (what.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << part << "\"";
    }
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

// A data folder with subject 5's walking (both sub-actions, 420 frames at 50 fps: 210 at 25,
// enough for every protocol's windows); flag() is its --data argument.
struct TinyWalkingData {
  TempDir dir;
  TinyWalkingData() {
    for (int sub = 1; sub <= 2; ++sub) {
      write_text(dir.path() / ("S5/walking_" + std::to_string(sub) + ".txt"),
                 synthetic_h36m_text(420, 0.5 * sub));
    }
  }
  std::string flag() const { return "--data " + dir.path().string(); }
};

// One run of the erd binary (ERD_BINARY): its exit code, and stdout and stderr apart (results
// go to stdout, progress and errors to stderr).
struct CliRun {
  int code;
  std::string out;
  std::string err;
};
inline CliRun run_erd(const std::string& args) {
  TempDir tmp;
  const std::string err_file = (tmp.path() / "stderr").string();
  const std::string cmd = std::string(ERD_BINARY) + " " + args + " 2>" + err_file;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  CliRun r{-1, "", ""};
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err_file);
  return r;
}

}  // namespace erd::testing
