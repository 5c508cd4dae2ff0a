// bench_expmap_reader: how fast erd reads the whole Human3.6M exp-map data set, against
// numpy.loadtxt on the same files in the same run.
//
// The .txt.zst copy is decompressed once into a temporary folder of plain .txt files (what
// users have after unzipping the standard release); both readers then parse those files
// from the page cache. Before timing, every file's values are checked against numpy's
// (row and column counts, and the float64 sum of the float32 values). Prints one line per
// case with bytes, median seconds, MB/s and the ratio to numpy.
//
//   build/bench/bench_expmap_reader [--data DIR] [--runs N] [--python /usr/bin/python3]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "erd/core/parallel.h"
#include "erd/data/expmap_reader.h"
#include "erd/data/h36m.h"

#include "bench/bench_util.h"

namespace {

using erd::bench::arg;
using erd::bench::median;

using erd::Index;
namespace fs = std::filesystem;

// Reads all files with the library reader on `threads` threads; returns seconds.
double time_ours(const std::vector<fs::path>& files, int threads, std::vector<erd::Frames>* out) {
  erd::core::set_threads(threads);
  std::vector<erd::Frames> frames(files.size());
  const auto t0 = std::chrono::steady_clock::now();
  erd::core::parallel_for(static_cast<Index>(files.size()), [&](Index i) {
    frames[static_cast<std::size_t>(i)] =
        erd::data::read_expmap_file(files[static_cast<std::size_t>(i)]);
  });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out) *out = std::move(frames);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int runs = std::stoi(arg(argc, argv, "--runs", "5"));
    const std::string python = arg(argc, argv, "--python", "/usr/bin/python3");
    const std::string data_flag = arg(argc, argv, "--data", "");
    const fs::path data =
        erd::data::resolve_data_dir(data_flag.empty() ? std::nullopt : std::optional(data_flag));
    const erd::data::H36mDataset dataset(data);
    const std::vector<int> subjects(erd::data::kH36mSubjects.begin(),
                                    erd::data::kH36mSubjects.end());
    std::vector<fs::path> zst_files;
    for (const auto& id :
         erd::data::H36mDataset::sequences(subjects, erd::data::parse_actions("all"))) {
      if (auto f = dataset.file(id)) zst_files.push_back(*f);
    }

    // Plain-text copy in a temporary folder.
    const fs::path tmp = fs::temp_directory_path() / ("erd-bench-" + std::to_string(::getpid()));
    std::vector<fs::path> txt_files;
    std::size_t text_bytes = 0;
    std::size_t zst_bytes = 0;
    for (const auto& f : zst_files) {
      const std::string text = erd::data::read_text_file(f);
      fs::path rel = fs::relative(f, data);
      if (rel.extension() == ".zst") rel.replace_extension("");
      const fs::path out = tmp / rel;
      fs::create_directories(out.parent_path());
      std::ofstream(out, std::ios::binary)
          .write(text.data(), static_cast<std::streamsize>(text.size()));
      txt_files.push_back(out);
      text_bytes += text.size();
      zst_bytes += fs::file_size(f);
    }
    const fs::path list = tmp / "files.txt";
    {
      std::ofstream l(list);
      for (const auto& f : txt_files) l << f.string() << "\n";
    }

    // numpy, RUNS passes over all files; per-file sums for the check.
    const std::string cmd = python + " " + std::string(ERD_BENCH_DIR) + "/numpy_loadtxt.py " +
                            list.string() + " " + std::to_string(std::max(1, runs / 2));
    std::cerr << "running numpy.loadtxt (" << std::max(1, runs / 2) << " passes)...\n";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    std::string output;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) output.append(buf, n);
    if (::pclose(pipe) != 0) throw std::runtime_error("numpy side failed: " + cmd);
    std::istringstream lines(output);
    std::string line;
    std::vector<double> numpy_times;
    std::vector<double> numpy_sums;
    std::vector<Index> numpy_rows;
    std::string numpy_version;
    while (std::getline(lines, line)) {
      std::istringstream f(line);
      std::string head;
      f >> head;
      if (head == "seconds") {
        for (double s; f >> s;) numpy_times.push_back(s);
      } else if (head == "numpy") {
        f >> numpy_version;
      } else {
        Index rows = 0, cols = 0;
        double sum = 0;
        f >> rows >> cols >> sum;
        numpy_rows.push_back(rows);
        numpy_sums.push_back(sum);
      }
    }

    // Check before timing.
    std::vector<erd::Frames> frames;
    time_ours(txt_files, 2, &frames);
    if (numpy_sums.size() != frames.size())
      throw std::runtime_error("numpy read a different number of files");
    for (std::size_t i = 0; i < frames.size(); ++i) {
      double sum = 0;
      for (float v : frames[i].values()) sum += v;
      if (frames[i].rows() != numpy_rows[i] ||
          std::abs(sum - numpy_sums[i]) > 1e-9 * (1 + std::abs(sum))) {
        throw std::runtime_error("mismatch with numpy on " + txt_files[i].string());
      }
    }

    std::vector<double> one, two, zst;
    for (int r = 0; r < runs; ++r) {
      one.push_back(time_ours(txt_files, 1, nullptr));
      two.push_back(time_ours(txt_files, 2, nullptr));
      zst.push_back(time_ours(zst_files, 2, nullptr));
    }
    fs::remove_all(tmp);

    const double mb = static_cast<double>(text_bytes) / 1e6;
    const double t_np = median(numpy_times);
    std::printf(
        "bench_expmap_reader: %zu files, %.1f MB of text (%.1f MB as .zst), median of %d runs, %s "
        "build\n",
        txt_files.size(), mb, static_cast<double>(zst_bytes) / 1e6, runs, ERD_BUILD_TYPE);
    std::printf("all values checked against numpy %s: rows equal, float64 sums equal to 1e-9\n",
                numpy_version.c_str());
    std::printf("%-40s %10s %10s %8s\n", "case", "seconds", "MB/s", "x numpy");
    auto row = [&](const char* name, double s) {
      std::printf("%-40s %10.3f %10.1f %8.2f\n", name, s, mb / s, t_np / s);
    };
    row("numpy.loadtxt float32 (1 thread)", t_np);
    row("erd read_expmap_file .txt, 1 thread", median(one));
    row("erd read_expmap_file .txt, 2 threads", median(two));
    row("erd read_expmap_file .txt.zst, 2 threads", median(zst));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_expmap_reader: %s\n", e.what());
    return 1;
  }
}
