#include "erd/cli/cmd_render.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "erd/cli/cmd_predict.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/data/motion.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_motion.h"
#include "erd/io/gif.h"
#include "erd/io/video.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/render/font.h"
#include "erd/render/skeleton_renderer.h"

namespace erd::cli {
namespace {

struct Row {
  Frames frames;                  // 25 fps, 99 dims (or a BVH file's skeleton's)
  Index observed = 0;             // leading frames drawn in the prefix colours
  std::string label;              // drawn in the row's top-left corner
  const Frames* ghost = nullptr;  // --overlay: the ground truth drawn in grey in its tiles
  std::shared_ptr<const kinematics::Skeleton> skeleton;  // null: Human3.6M
  double root_steps = 2.0;  // raw steps per drawn frame (the test windows: 50 fps kept at 25)
};

// A BVH file as a row: resampled to 25 fps and scaled so that its first pose is 1.7 m tall,
// since the renderer's limb sizes and camera are in millimetres whatever the file's units.
Row bvh_row(const std::string& file) {
  const io::Bvh bvh = io::read_bvh(file);
  const io::BvhMotion unit = io::bvh_to_motion(bvh, {25.0, 1.0});
  double low = 0.0, high = 0.0;
  for (const auto& q :
       kinematics::joint_positions_root_relative(unit.skeleton, unit.frames.row(0))) {
    low = std::min(low, q.y());
    high = std::max(high, q.y());
  }
  ERD_CHECK(high - low > 0, ErrorKind::kInvalidArgument, file, ": its first pose has no height");
  io::BvhMotion m = io::bvh_to_motion(bvh, {25.0, 1700.0 / (high - low)});
  Row row{std::move(m.frames),
          0,
          std::filesystem::path(file).filename().string(),
          nullptr,
          std::make_shared<const kinematics::Skeleton>(std::move(m.skeleton)),
          1.0};
  return row;
}

constexpr render::Palette kObserved{{30, 130, 60}, {120, 190, 90}, {70, 120, 80}};
constexpr render::Palette kFuture{{40, 90, 200}, {210, 50, 40}, {90, 90, 90}};
constexpr render::Palette kGhost{{185, 185, 190}, {185, 185, 190}, {185, 185, 190}};

// Joint positions of the frames `which` of a motion: root-relative (treadmill) or on the
// integrated root trajectory from the motion's first frame. A 25 fps stream kept from 50 fps
// data holds the increments of every other raw frame (docs/spec/protocol.md 1.3), so each increment
// stands for `root_steps` raw steps and is scaled by it before integrating.
std::vector<std::vector<Eigen::Vector3d>> poses_of(const kinematics::Skeleton& skeleton,
                                                   const Frames& frames,
                                                   const std::vector<Index>& which, bool global,
                                                   double root_steps) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  if (!global) {
    for (Index t : which)
      out.push_back(kinematics::joint_positions_root_relative(skeleton, frames.row(t)));
    return out;
  }
  Frames scaled = frames;
  for (Index t = 0; t < scaled.rows(); ++t) {
    for (Index d = 0; d < 6; ++d) scaled(t, d) *= static_cast<float>(root_steps);
  }
  const kinematics::RootTrajectory traj = kinematics::integrate_root(scaled);
  for (Index t : which) {
    out.push_back(kinematics::joint_positions(skeleton, frames.row(t),
                                              traj.rotation[static_cast<std::size_t>(t)],
                                              traj.position[static_cast<std::size_t>(t)]));
  }
  return out;
}

}  // namespace

CLI::App* add_render(CLI::App& app, RenderFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw motion as a filmstrip PNG (one row per motion, or a model's Figure 2)");
  cmd->add_option("--motion", f.motions,
                  "Exp-map text or BVH files (any skeleton), one row each (repeat the flag)");
  cmd->add_option("--fps", f.fps, "Frame rate of the --motion files (resampled to 25)")
      ->capture_default_str();
  cmd->add_option("--model", f.model,
                  "Models or baselines, comma-separated: draw the truth and each one's prediction "
                  "for a test window (the paper's Figure 2)");
  add_prefix_flags(*cmd, f.prefix);
  cmd->add_option("--start", f.start, "--motion: first frame (25 fps) of the strip")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--every", f.every, "Frames (25 fps) between tiles")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--count", f.count,
                  "Tiles per row; a GIF or MP4 plays them as frames (up to 3000: 2 min at 25 "
                  "fps), a PNG holds at most 100")
      ->check(CLI::Range(1, 3000))
      ->capture_default_str();
  cmd->add_option("--size", f.size, "Tile width in pixels (height is 1.25x)")
      ->check(CLI::Range(32, 2000))
      ->capture_default_str();
  cmd->add_option("--camera", f.camera,
                  "treadmill (root-relative, the body in place), fixed (the root trajectory, one "
                  "camera per row) or follow (the trajectory, the camera on the body)")
      ->check(CLI::IsMember({"treadmill", "fixed", "follow"}))
      ->capture_default_str();
  cmd->add_flag("--overlay", f.overlay,
                "--model: draw the ground truth in grey inside every model's tiles");
  cmd->add_option("--out", f.out,
                  "PNG (a filmstrip), GIF or MP4 (an animation, rows side by side) to write")
      ->required();
  return cmd;
}

int run_render(const RenderFlags& f, bool quiet) {
  ERD_CHECK(f.motions.empty() != f.model.empty(), ErrorKind::kInvalidArgument,
            "render: give --motion files or --model");
  ERD_CHECK(!f.overlay || !f.model.empty(), ErrorKind::kInvalidArgument,
            "render --overlay: draws the ground truth into model rows, so it needs --model");
  std::vector<Row> rows;
  if (!f.model.empty()) {
    const Index future = f.every * f.count;
    const Prefix prefix = load_prefix(f.prefix, future);
    ERD_CHECK(prefix.truth.has_value(), ErrorKind::kInvalidArgument,
              "render --model: needs a test window, not --input");
    auto joined = [&](const Frames& tail) {
      Frames all(prefix.observed.rows() + tail.rows(), prefix.observed.cols());
      for (Index t = 0; t < all.rows(); ++t) {
        const auto src = t < prefix.observed.rows() ? prefix.observed.row(t)
                                                    : tail.row(t - prefix.observed.rows());
        std::copy(src.begin(), src.end(), all.row(t).begin());
      }
      return all;
    };
    // The last observed frames, then the future: the tiles straddle the prediction start.
    rows.reserve(1 + split_commas(f.model).size());  // ghosts point into rows[0]
    rows.push_back(
        {joined(*prefix.truth), prefix.observed.rows(), "ground truth", nullptr, nullptr, 2.0});
    for (const std::string& model : split_commas(f.model)) {
      const Frames predicted = continue_and_write(model, prefix, prefix.truth->rows(), false, 1,
                                                  "/dev/null", f.prefix.data);
      rows.push_back({joined(predicted), prefix.observed.rows(),
                      std::filesystem::path(model).stem().string(),
                      f.overlay ? &rows.front().frames : nullptr, nullptr, 2.0});
    }
  } else {
    const long step = std::lround(f.fps / 25.0);
    ERD_CHECK(step >= 1 && std::abs(f.fps - 25.0 * static_cast<double>(step)) < 1e-9,
              ErrorKind::kInvalidArgument, "--fps: ", f.fps, " is not a multiple of 25");
    for (const auto& file : f.motions) {
      if (file.ends_with(".bvh") || file.ends_with(".BVH")) {
        rows.push_back(bvh_row(file));
        continue;
      }
      const Frames raw = data::read_expmap_file(file, kinematics::kH36mDims);
      rows.push_back(
          {data::subsample({raw, f.fps, &kinematics::h36m_skeleton(), file}, step).frames, 0,
           std::filesystem::path(file).filename().string(), nullptr, nullptr,
           static_cast<double>(step)});
    }
  }
  const Index tile_w = f.size, tile_h = f.size * 5 / 4;
  render::SkeletonRenderer renderer({tile_w, tile_h, 28.0, {250, 250, 250}, true});
  // A PNG is a sheet (rows of tiles); a GIF plays the tiles as frames, the rows side by side.
  const bool mp4 = f.out.ends_with(".mp4");
  const bool gif = f.out.ends_with(".gif") || mp4;  // both play the tiles as frames
  ERD_CHECK(gif || f.count <= 100, ErrorKind::kInvalidArgument, "render --count ", f.count,
            ": a PNG sheet holds at most 100 tiles a row (a .gif or .mp4 --out plays more)");
  // Only the output's own images: 1500 frames of a minute's animation need no sheet, nor a
  // sheet its frames.
  io::Image sheet =
      gif ? io::Image() : io::Image(tile_w * f.count, tile_h * static_cast<Index>(rows.size()));
  std::vector<io::Image> frames(gif ? static_cast<std::size_t>(f.count) : 0,
                                io::Image(tile_w * static_cast<Index>(rows.size()), tile_h));
  // Side by side (GIF, MP4), each label must fit its own column: the 2x font when every
  // label fits, else the 1x font, a label cut to its column if even that is too wide.
  const Index label_room = tile_w - 12;
  Index label_scale = 2;
  for (const Row& row : rows)
    if (render::text_width(row.label, 2) > label_room) label_scale = 1;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Row& row = rows[r];
    // Tiles end just after the prefix when there is one, else start at the first frame.
    const Index first = row.observed > 0 ? std::max<Index>(0, row.observed - 2 * f.every) : f.start;
    std::vector<Index> which;
    for (Index k = 0; k < f.count; ++k) {
      const Index t = first + k * f.every;
      if (t >= row.frames.rows()) break;
      which.push_back(t);
    }
    const bool global = f.camera != "treadmill";
    const kinematics::Skeleton& skeleton =
        row.skeleton ? *row.skeleton : kinematics::h36m_skeleton();
    std::vector<std::vector<Eigen::Vector3d>> poses =
        poses_of(skeleton, row.frames, which, global, row.root_steps);
    std::vector<std::vector<Eigen::Vector3d>> ghosts;
    if (row.ghost) ghosts = poses_of(skeleton, *row.ghost, which, global, row.root_steps);
    double lowest = 0.0;
    for (const auto* set : {&poses, &ghosts}) {
      for (const auto& p : *set) {
        for (const auto& q : p) lowest = std::min(lowest, q.y());
      }
    }
    for (auto* set : {&poses, &ghosts}) {
      for (auto& p : *set) {
        for (auto& q : p) q.y() -= lowest;  // stand on the floor
      }
    }
    std::vector<std::vector<Eigen::Vector3d>> framed = poses;
    framed.insert(framed.end(), ghosts.begin(), ghosts.end());
    const render::Camera row_camera = renderer.camera_for(framed);
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const bool observed = which[k] < row.observed;
      std::vector<render::Figure> figures;
      figures.reserve(2);  // also keeps GCC 12 from a false -Wstringop-overflow on the push_backs
      // The ghost first: where both are at the same place the prediction wins the z-test.
      if (row.ghost && !observed) figures.push_back({&ghosts[k], kGhost});
      figures.push_back({&poses[k], observed ? kObserved : kFuture});
      // follow: a camera of the row's framing, moved to this tile's body.
      render::Camera camera = row_camera;
      if (f.camera == "follow") {
        const render::Camera own = renderer.camera_for({poses[k]});
        const Eigen::Vector3d shift(own.target.x() - row_camera.target.x(), 0.0,
                                    own.target.z() - row_camera.target.z());
        camera.eye += shift;
        camera.target += shift;
      }
      const io::Image tile = renderer.render(skeleton, figures, camera);
      if (gif) {
        frames[k].paste(tile, static_cast<Index>(r) * tile_w, 0);
        std::string text = row.label;
        while (text.size() > 1 && render::text_width(text, label_scale) > label_room)
          text.pop_back();
        render::draw_text(frames[k], static_cast<Index>(r) * tile_w + 6, 6, text, {60, 60, 60},
                          label_scale);
      } else {
        sheet.paste(tile, static_cast<Index>(k) * tile_w, static_cast<Index>(r) * tile_h);
      }
    }
    if (!gif)
      render::draw_text(sheet, 6, static_cast<Index>(r) * tile_h + 6, row.label, {60, 60, 60}, 2);
  }
  if (mp4) {
    io::write_mp4(f.out, frames, 25.0 / static_cast<double>(f.every));
    if (!quiet) std::cerr << "render: " << f.out << " (" << frames.size() << " frames)\n";
    return 0;
  }
  if (gif) {
    // Real time: --every frames at 25 fps is 4 * every hundredths of a second.
    io::write_gif(f.out, frames, static_cast<int>(4 * f.every));
    if (!quiet) std::cerr << "render: " << f.out << " (" << frames.size() << " frames)\n";
    return 0;
  }
  io::write_png(f.out, sheet);
  if (!quiet)
    std::cerr << "render: " << f.out << " (" << sheet.width() << "x" << sheet.height() << ")\n";
  return 0;
}

}  // namespace erd::cli
