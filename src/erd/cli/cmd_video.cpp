#include "erd/cli/cmd_video.h"

#include <chrono>
#include <cmath>
#include <iostream>

#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/io/gif.h"
#include "erd/io/image.h"
#include "erd/video/camera.h"
#include "erd/video/person_renderer.h"
#include "erd/video/targets.h"
#include "erd/video/world.h"

namespace erd::cli {

CLI::App* add_video_render(CLI::App& app, VideoRenderFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-render", "Render the person crops of the video tasks from the mocap (PNG or GIF)");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--subject", f.subject, "Human3.6M subject")->capture_default_str();
  cmd->add_option("--action", f.action, "Action")->capture_default_str();
  cmd->add_option("--subaction", f.subaction, "Sub-action, 1 or 2")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_option("--camera", f.camera, "Camera 1..4")->check(CLI::Range(1, 4))->capture_default_str();
  cmd->add_option("--seed", f.seed, "Seed of the look, the room and the noise")->capture_default_str();
  cmd->add_option("--start", f.start, "First frame (50 fps)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--every", f.every, "Frames (50 fps) between crops")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--count", f.count, "Crops")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--size", f.size, "Crop size in pixels")
      ->check(CLI::Range(16, 1024))
      ->capture_default_str();
  cmd->add_flag("--maps", f.maps, "PNG: a second row with the 12x12 heat-map targets");
  cmd->add_option("--out", f.out, "PNG (a filmstrip) or GIF (an animation)")->required();
  return cmd;
}

int run_video_render(const VideoRenderFlags& f, bool quiet) {
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  const data::SequenceId id{f.subject, f.action, f.subaction};
  const data::Motion m = dataset.load(id);
  const std::string name = data::sequence_name(id);
  const video::WorldMotion world = video::place_in_world(m.frames, f.seed);
  const video::Camera cam = video::h36m_camera(f.subject, f.camera);
  const video::Look look = video::look_for(f.seed, name, f.camera);
  const Index S = f.size;
  std::vector<io::Image> crops, maps;
  const auto begin = std::chrono::steady_clock::now();
  for (Index k = 0; k < f.count; ++k) {
    const Index t = f.start + k * f.every;
    if (t >= m.frames.rows()) break;
    const auto& joints = world.joints[static_cast<std::size_t>(t)];
    std::vector<Eigen::Vector2d> image_joints;
    for (Index j : video::kVideoJoints) image_joints.push_back(cam.project(joints[static_cast<std::size_t>(j)]));
    const video::PersonBox box = video::person_box(image_joints);
    const video::PersonBox window = video::crop_of(box);
    const video::Camera crop = cam.crop(window.x0, window.y0, window.side, S);
    crops.push_back(
        video::render_person(joints, crop, look, video::frame_noise_seed(look, t)).image);
    if (!f.maps) continue;
    // The targets over a dimmed crop: each cell of the 12x12 grid shaded by the largest map.
    const std::vector<float> h = video::heat_maps(image_joints, box, 12, 1.0);
    io::Image shown = crops.back();
    for (Index y = 0; y < S; ++y) {
      for (Index x = 0; x < S; ++x) {
        // Crop pixel -> image pixel -> grid cell of the box.
        const Eigen::Vector2d p(window.x0 + (x + 0.5) * window.side / S, window.y0 + (y + 0.5) * window.side / S);
        const Eigen::Vector2d g = video::to_grid(p, box, 12);
        double v = 0;
        if (g.x() >= 0 && g.y() >= 0 && g.x() < 12 && g.y() < 12) {
          const Index cell = static_cast<Index>(g.y()) * 12 + static_cast<Index>(g.x());
          for (Index j = 0; j < video::kVideoJointCount; ++j) v = std::max<double>(v, h[j * 144 + cell]);
        }
        io::Rgb& px = shown.at(x, y);
        px = {static_cast<std::uint8_t>(px.r / 3 + 170 * v), static_cast<std::uint8_t>(px.g / 3 + 40 * v),
              static_cast<std::uint8_t>(px.b / 3)};
      }
    }
    maps.push_back(std::move(shown));
  }
  ERD_CHECK(!crops.empty(), ErrorKind::kInvalidArgument, name, " has ", m.frames.rows(),
            " frames; --start ", f.start, " is past its end");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  if (f.out.ends_with(".gif")) {
    io::write_gif(f.out, crops, static_cast<int>(2 * f.every));  // 50 fps: 2 cs a frame
  } else {
    const Index n = static_cast<Index>(crops.size());
    io::Image sheet(S * n, S * (maps.empty() ? 1 : 2));
    for (Index k = 0; k < n; ++k) {
      sheet.paste(crops[static_cast<std::size_t>(k)], k * S, 0);
      if (!maps.empty()) sheet.paste(maps[static_cast<std::size_t>(k)], k * S, S);
    }
    io::write_png(f.out, sheet);
  }
  if (!quiet) {
    std::cerr << "video-render: " << f.out << ", " << crops.size() << " crops of " << name
              << " camera " << f.camera << " (" << S << "x" << S << ", "
              << 1000.0 * seconds / static_cast<double>(crops.size()) << " ms each); vertical fit "
              << world.floor_cost << " mm\n";
  }
  return 0;
}

}  // namespace erd::cli
