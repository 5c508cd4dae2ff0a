// bench_render: how fast the software renderer draws skeleton video. Renders the first 250
// frames (10 s at 25 fps) of subject 5 walking_1 at 640x480 on one thread as `erd render --out
// x.mp4` draws a clip (root-relative forward kinematics per frame, one camera for the clip,
// included in the time; the H.264 encoding is ffmpeg's) as the median of N runs, and checks
// that every frame has body pixels. Prints frames, seconds and
// frames per second; the issue asks for real time, 25 fps.
//
//   build/bench/bench_render [--runs N] [--data DIR]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "erd/data/h36m.h"
#include "erd/data/motion.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/render/skeleton_renderer.h"

int main(int argc, char** argv) {
  int runs = 5;
  std::optional<std::string> data;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--runs") runs = std::max(1, std::atoi(argv[i + 1]));
    if (std::string(argv[i]) == "--data") data = argv[i + 1];
  }
  const auto dir = erd::data::find_data_dir(data);
  if (!dir) {
    std::fprintf(stderr, "bench_render: no data set (--data DIR or $ERD_DATA)\n");
    return 1;
  }
  const erd::data::H36mDataset dataset(*dir);
  const erd::Frames clip =
      erd::data::subsample(dataset.load({5, "walking", 1})).frames.slice_rows(0, 250);
  const auto& skeleton = erd::kinematics::h36m_skeleton();
  erd::render::RenderOptions options;
  options.width = 640;
  options.height = 480;
  const erd::render::SkeletonRenderer renderer(options);
  std::vector<double> seconds;
  long long body_pixels_min = -1;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::vector<Eigen::Vector3d>> poses;
    for (erd::Index t = 0; t < clip.rows(); ++t)
      poses.push_back(erd::kinematics::joint_positions_root_relative(skeleton, clip.row(t)));
    const erd::render::Camera camera = renderer.camera_for(poses);
    for (const auto& joints : poses) {
      const erd::io::Image img = renderer.render(skeleton, joints, camera);
      if (r == 0) {
        long long body = 0;
        for (const auto& p : img.pixels()) body += p.r > p.g + 60 || p.b > p.g + 60;
        body_pixels_min = body_pixels_min < 0 ? body : std::min(body_pixels_min, body);
      }
    }
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (body_pixels_min < 500) {
    std::fprintf(stderr, "bench_render: a frame has only %lld body pixels\n", body_pixels_min);
    return 1;
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  std::printf(
      "bench_render: %lld frames at 640x480, 1 thread, median of %d runs: %.3f s, %.1f "
      "frames/s (%s build; fewest body pixels in a frame %lld)\n",
      static_cast<long long>(clip.rows()), runs, median, static_cast<double>(clip.rows()) / median,
      ERD_BUILD_TYPE, body_pixels_min);
  return 0;
}
