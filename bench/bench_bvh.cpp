// bench_bvh: how fast erd reads a long BVH capture. Builds a 10-minute, 120 fps file from the
// CMU walk of Debian's assimp-testmodels (its 2752 frames repeated to 72,000), writes it to a
// temporary file, checks that every value read equals the source's, then times read_bvh
// (map + parse) as the median of N runs. Prints frames, channels, MB, seconds and MB/s.
//
//   build/bench/bench_bvh [--runs N]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "erd/io/atomic_file.h"
#include "erd/io/bvh.h"

int main(int argc, char** argv) {
  int runs = 5;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
  const std::filesystem::path cmu = "/usr/share/assimp/models/BVH/01_01.bvh";
  if (!std::filesystem::exists(cmu)) {
    std::fprintf(stderr, "bench_bvh: %s not found (apt install assimp-testmodels)\n", cmu.c_str());
    return 1;
  }
  const erd::io::Bvh src = erd::io::read_bvh(cmu);
  erd::io::Bvh big = src;
  big.frames = 120 * 600;
  big.values.clear();
  for (erd::Index f = 0; f < big.frames; ++f) {
    const auto row = src.values.begin() + (f % src.frames) * src.channels;
    big.values.insert(big.values.end(), row, row + src.channels);
  }
  const std::string text = erd::io::format_bvh(big);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("bench_bvh_" + std::to_string(::getpid()) + ".bvh");
  erd::io::write_file_atomic(file, text);
  // Check first: the values read are the ones written (to the writer's 6 decimals).
  const erd::io::Bvh back = erd::io::read_bvh(file);
  double worst = 0.0;
  for (std::size_t k = 0; k < big.values.size(); ++k)
    worst = std::max(worst, std::abs(back.values[k] - big.values[k]));
  if (back.frames != big.frames || worst > 5e-7) {
    std::fprintf(stderr, "bench_bvh: read back differs (worst %g)\n", worst);
    return 1;
  }
  std::vector<double> seconds;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const erd::io::Bvh b = erd::io::read_bvh(file);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (b.frames != big.frames) return 1;
  }
  std::filesystem::remove(file);
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2], mb = static_cast<double>(text.size()) / 1e6;
  std::printf(
      "bvh read: %ld frames x %ld channels, %.1f MB, median of %d: %.3f s, %.0f MB/s (%s)\n",
      static_cast<long>(big.frames), static_cast<long>(big.channels), mb, runs, median, mb / median,
      ERD_BUILD_TYPE);
  return 0;
}
