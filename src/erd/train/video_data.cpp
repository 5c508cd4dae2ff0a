#include "erd/train/video_data.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <array>
#include <atomic>
#include <span>

#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/core/rng.h"

namespace erd::train {
namespace {

void to_planes(const io::Image& img, float* out) {
  const Index W = img.width(), H = img.height(), P = W * H;
  for (Index y = 0; y < H; ++y) {
    for (Index x = 0; x < W; ++x) {
      const io::Rgb& p = img.at(x, y);
      const Index i = y * W + x;
      out[i] = p.r / 255.0f - 0.5f;
      out[P + i] = p.g / 255.0f - 0.5f;
      out[2 * P + i] = p.b / 255.0f - 0.5f;
    }
  }
}

}  // namespace

VideoData::VideoData(const data::H36mDataset& dataset, const std::vector<int>& subjects,
                     const std::vector<std::string>& actions, std::uint64_t seed,
                     ProgressSink& progress, const video::RenderOptions& options)
    : seed_(seed), options_(options) {
  ERD_CHECK(options.blur_samples >= 1, ErrorKind::kInvalidArgument, "video data: ", options.blur_samples,
            " blur samples, expected at least 1");
  std::vector<data::SequenceId> ids;
  for (const auto& id : data::H36mDataset::sequences(subjects, actions))
    if (dataset.has(id)) ids.push_back(id);
  ERD_CHECK(!ids.empty(), ErrorKind::kNotFound, "video data: no files for these subjects and actions in ",
            dataset.root().string());
  sequences_.resize(ids.size());
  progress.begin("placing sequences", static_cast<Index>(ids.size()));
  std::atomic<Index> done{0};
  core::parallel_for(static_cast<Index>(ids.size()), [&](Index i) {
    const auto& id = ids[static_cast<std::size_t>(i)];
    const data::Motion m = dataset.load(id);
    Sequence& s = sequences_[static_cast<std::size_t>(i)];
    s.name = data::sequence_name(id);
    s.subject = id.subject;
    const std::array<double, 32> bones = video::bone_scales(seed, id.subject, options.bone_scale);
    video::WorldMotion w = video::place_in_world(m.frames, seed, 40.0,
                                                 options.bone_scale > 0 ? std::span<const double>(bones)
                                                                        : std::span<const double>());
    // Placed from the 50 fps motion, as erd video-render places it.
    if (options.furniture) s.furniture = video::furniture_for(w.joints, seed, s.name);
    // 25 fps: the even frames, the stream the motion experiments also use.
    for (std::size_t t = 0; t < w.joints.size(); t += 2) s.joints.push_back(std::move(w.joints[t]));
    progress.advance(++done);
  });
  progress.end();
}

Index VideoData::frames(Index s) const {
  ERD_CHECK(s >= 0 && s < sequences(), ErrorKind::kInvalidArgument, "video data: no sequence ", s);
  return static_cast<Index>(sequences_[static_cast<std::size_t>(s)].joints.size());
}

VideoSample VideoData::render(Index s, int camera, Index frame, const RenderSpec& spec, float* fine,
                              float* coarse, float* maps) const {
  ERD_CHECK(frame >= 0 && frame < frames(s), ErrorKind::kInvalidArgument, name(s), ": frame ",
            frame, " of ", frames(s));
  const Sequence& seq = sequences_[static_cast<std::size_t>(s)];
  const auto& joints = seq.joints[static_cast<std::size_t>(frame)];
  const video::Camera cam = video::h36m_camera(seq.subject, camera);
  VideoSample out;
  for (Index j : video::kVideoJoints) out.joints.push_back(cam.project(joints[static_cast<std::size_t>(j)]));
  out.box = options_.tracker_box
                ? video::tracker_box(seq.joints, frame, 1, cam, video::tracker_stream(seed_, seq.name, camera))
                : video::person_box(out.joints);
  if (spec.box) {
    out.box = *spec.box;
  } else if (spec.jitter > 0 && spec.smooth_jitter) {
    Rng rng = Rng(seed_).split("smooth-jitter/" + seq.name + "/" + std::to_string(camera));
    double u[3];
    for (double& v : u) {
      const double period = rng.uniform(25.0, 75.0), phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
      v = std::sin(2.0 * std::numbers::pi * static_cast<double>(frame) / period + phase);
    }
    const double side = out.box.side * (1.0 + spec.jitter * u[0]);
    const Eigen::Vector2d c = out.box.centre() + out.box.side * spec.jitter * Eigen::Vector2d(u[1], u[2]);
    out.box = {c.x() - side / 2, c.y() - side / 2, side};
  } else if (spec.jitter > 0) {
    Rng rng = Rng(seed_).split("jitter/" + seq.name + "/" + std::to_string(camera) + "/" +
                               std::to_string(frame));
    const double side = out.box.side * (1.0 + spec.jitter * rng.uniform(-1.0, 1.0));
    const Eigen::Vector2d c = out.box.centre() + out.box.side * spec.jitter *
                                                     Eigen::Vector2d(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    out.box = {c.x() - side / 2, c.y() - side / 2, side};
  }
  out.normaliser = (out.joints[video::kLeftHipSlot] - out.joints[video::kRightShoulderSlot]).norm();
  if (fine == nullptr && coarse == nullptr && maps == nullptr) return out;  // geometry only
  const video::PersonBox window = video::crop_of(out.box);
  const video::Camera crop = cam.crop(window.x0, window.y0, window.side, spec.size);
  const video::Look look = video::look_for(seed_, seq.name, camera);
  // Blur over the 40 ms before the frame: from the frame before (the first frame has none).
  const video::Scene scene{seq.furniture, &seq.joints[static_cast<std::size_t>(std::max<Index>(frame - 1, 0))],
                           options_.blur_samples};
  const video::RenderedCrop r =
      video::render_person(joints, crop, look, video::frame_noise_seed(look, frame), scene);
  for (std::size_t k = 0; k < out.joints.size(); ++k) {
    const Index j = video::kVideoJoints[k];
    const Eigen::Vector3d& p = joints[static_cast<std::size_t>(j)];
    out.visible.push_back(video::joint_visible(r.depth, spec.size, crop.project(p), crop.to_camera(p).z(), j,
                                               look.radius_scale * look.torso_width));
  }
  if (fine != nullptr) to_planes(r.image, fine);
  if (coarse != nullptr) to_planes(video::downsample2(r.image), coarse);
  if (maps != nullptr) {
    const std::vector<float> h =
        video::heat_maps(out.joints, out.box, spec.grid, static_cast<double>(spec.grid) / 12.0);
    std::copy(h.begin(), h.end(), maps);
  }
  return out;
}

void VideoData::maps_on(Index s, int camera, Index frame, const video::PersonBox& box, Index grid,
                        float* maps) const {
  VideoSample target = render(s, camera, frame, {128, 0.0, grid}, nullptr, nullptr, nullptr);
  for (auto& p : target.joints) p = video::clamp_to_box(p, box);
  const std::vector<float> h = video::heat_maps(target.joints, box, grid, static_cast<double>(grid) / 12.0);
  std::copy(h.begin(), h.end(), maps);
}

}  // namespace erd::train
