#include "erd/cli/cmd_video.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <span>

#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/io/gif.h"
#include "erd/io/image.h"
#include "erd/video/camera.h"
#include "erd/video/person_renderer.h"
#include "erd/video/targets.h"
#include "erd/video/world.h"

namespace erd::cli {

void add_render_options(CLI::App& cmd, video::RenderOptions& o) {
  // One help group, so that the four read together and their shared default shows.
  const std::string group =
      "Rendering (all off by default: the crops of the shipped models, bit for bit)";
  cmd.add_flag(
         "--furniture", o.furniture,
         "A chair or stool under the pelvis where the actor sits for 2 s or more, and for half "
         "of such sequences a table in front; they hide the legs as real ones do, the joints "
         "stay labelled (default off)")
      ->group(group);
  cmd.add_option(
         "--bone-scale", o.bone_scale,
         "Bone-length variation a: each bone of a subject times 1 + a (u_subject + u_bone) / "
         "2, u ~ U(-1, 1) per (subject, seed), left and right alike; body and targets alike; "
         "0.08 gives +-8 % (default 0: off)")
      ->check(CLI::Range(0.0, 0.3))
      ->capture_default_str()
      ->group(group);
  cmd.add_option(
         "--blur-samples", o.blur_samples,
         "Motion blur: the light of this many renders averaged over the 40 ms before each "
         "frame, poses interpolated; each extra sample is one more ray cast, 0.3-1 ms at 128 px "
         "(default 1: off)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str()
      ->group(group);
  cmd.add_flag(
         "--tracker-box", o.tracker_box,
         "The person box of a tracker instead of the tight box around the true joints: it "
         "trails a moving person by 60 ms (exponential mean of 25 fps boxes, time constant 80 "
         "ms), drifts by 4 % of its side and scale (0.4 s correlation) and jitters by 1 % "
         "(default off)")
      ->group(group);
}

CLI::App* add_video_render(CLI::App& app, VideoRenderFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-render", "Render the person crops of the video tasks from the mocap (PNG or GIF)");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--subject", f.subject, "Human3.6M subject")->capture_default_str();
  cmd->add_option("--action", f.action, "Action")->capture_default_str();
  cmd->add_option("--subaction", f.subaction, "Sub-action, 1 or 2")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  cmd->add_option("--camera", f.camera, "Camera 1..4")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  cmd->add_option("--seed", f.seed, "Seed of the look, the room and the noise")
      ->capture_default_str();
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
  add_render_options(*cmd, f.render);
  return cmd;
}

int run_video_render(const VideoRenderFlags& f, bool quiet) {
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  const data::SequenceId id{f.subject, f.action, f.subaction};
  const data::Motion m = dataset.load(id);
  const std::string name = data::sequence_name(id);
  // The world of train::VideoData, from the 50 fps motion: the same bones and furniture.
  const std::array<double, 32> bones = video::bone_scales(f.seed, f.subject, f.render.bone_scale);
  const video::WorldMotion world = video::place_in_world(
      m.frames, f.seed, 40.0,
      f.render.bone_scale > 0 ? std::span<const double>(bones) : std::span<const double>());
  const std::vector<video::Solid> furniture = f.render.furniture
                                                  ? video::furniture_for(world.joints, f.seed, name)
                                                  : std::vector<video::Solid>();
  const video::Camera cam = video::h36m_camera(f.subject, f.camera);
  const video::Look look = video::look_for(f.seed, name, f.camera);
  const std::uint64_t tracker = video::tracker_stream(f.seed, name, f.camera);
  const Index S = f.size;
  std::vector<io::Image> crops, maps;
  const auto begin = std::chrono::steady_clock::now();
  for (Index k = 0; k < f.count; ++k) {
    const Index t = f.start + k * f.every;
    if (t >= m.frames.rows()) break;
    const auto& joints = world.joints[static_cast<std::size_t>(t)];
    std::vector<Eigen::Vector2d> image_joints;
    for (Index j : video::kVideoJoints)
      image_joints.push_back(cam.project(joints[static_cast<std::size_t>(j)]));
    // The tracker steps at 25 fps, every second frame of these (step 2), as in the video data.
    const video::PersonBox box = f.render.tracker_box
                                     ? video::tracker_box(world.joints, t, 2, cam, tracker)
                                     : video::person_box(image_joints);
    const video::PersonBox window = video::crop_of(box);
    const video::Camera crop = cam.crop(window.x0, window.y0, window.side, S);
    // Blur over the 40 ms before the frame: two frames at 50 fps.
    const video::Scene scene{furniture,
                             &world.joints[static_cast<std::size_t>(std::max<Index>(t - 2, 0))],
                             f.render.blur_samples};
    crops.push_back(
        video::render_person(joints, crop, look, video::frame_noise_seed(look, t), scene).image);
    if (!f.maps) continue;
    // The targets over a dimmed crop: each cell of the 12x12 grid shaded by the largest map.
    const std::vector<float> h = video::heat_maps(image_joints, box, 12, 1.0);
    io::Image shown = crops.back();
    for (Index y = 0; y < S; ++y) {
      for (Index x = 0; x < S; ++x) {
        // Crop pixel -> image pixel -> grid cell of the box.
        const Eigen::Vector2d p(window.x0 + (x + 0.5) * window.side / S,
                                window.y0 + (y + 0.5) * window.side / S);
        const Eigen::Vector2d g = video::to_grid(p, box, 12);
        double v = 0;
        if (g.x() >= 0 && g.y() >= 0 && g.x() < 12 && g.y() < 12) {
          const Index cell = static_cast<Index>(g.y()) * 12 + static_cast<Index>(g.x());
          for (Index j = 0; j < video::kVideoJointCount; ++j)
            v = std::max<double>(v, h[j * 144 + cell]);
        }
        io::Rgb& px = shown.at(x, y);
        px = {static_cast<std::uint8_t>(px.r / 3 + 170 * v),
              static_cast<std::uint8_t>(px.g / 3 + 40 * v), static_cast<std::uint8_t>(px.b / 3)};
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
              << world.floor_cost << " mm"
              << (f.render.is_default()
                      ? ""
                      : "; rendering: " + f.render.describe() +
                            (f.render.furniture
                                 ? " (" + std::to_string(furniture.size()) + " solids)"
                                 : ""))
              << "\n";
  }
  return 0;
}

}  // namespace erd::cli
