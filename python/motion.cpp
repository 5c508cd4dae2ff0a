// File: python/motion.cpp
//
// The Python module's motion half (docs/python.md): skeletons, rotation conversions and
// forward kinematics (kinematics/), BVH read and write (io/bvh*.h), PNG, GIF and MP4
// (io/image.h, io/gif.h, io/video.h) and the skeleton renderer (render/). Rotations are
// float64 and vectorised over leading dimensions ([..., 3] exp maps, [..., 3, 3] matrices,
// [..., 4] quaternions w, x, y, z); positions are millimetres, +y up; images are uint8
// [height, width, 3] RGB.
#include <algorithm>
#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "erd/io/atomic_file.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_h36m.h"
#include "erd/io/bvh_motion.h"
#include "erd/io/gif.h"
#include "erd/io/video.h"
#include "erd/kinematics/forward_kinematics.h"
#include "erd/kinematics/rotation.h"
#include "erd/render/font.h"
#include "erd/render/skeleton_renderer.h"

#include "python/arrays.h"

namespace erd::python {
namespace {

using namespace pybind11::literals;

// Applies `fn` to every trailing block of `in` ([..., in_tail]), giving [..., out_tail].
py::array_t<double> map_blocks(const DoubleArray& in, const std::vector<py::ssize_t>& in_tail,
                               const std::vector<py::ssize_t>& out_tail, std::string_view where,
                               std::string_view what,
                               const std::function<void(const double*, double*)>& fn) {
  const auto tail = static_cast<py::ssize_t>(in_tail.size());
  std::string expected = "[...";
  for (py::ssize_t d : in_tail) expected += ", " + std::to_string(d);
  expected += "]";
  bool fits = in.ndim() >= tail;
  for (py::ssize_t k = 0; fits && k < tail; ++k)
    fits = in.shape(in.ndim() - tail + k) == in_tail[k];
  ERD_CHECK(fits, ErrorKind::kShape, where, ": ", what, " has shape ", shape_string(in),
            ", expected ", expected);
  std::vector<py::ssize_t> shape(in.shape(), in.shape() + in.ndim() - tail);
  py::ssize_t in_size = 1, out_size = 1;
  for (py::ssize_t d : in_tail) in_size *= d;
  for (py::ssize_t d : out_tail) out_size *= d;
  shape.insert(shape.end(), out_tail.begin(), out_tail.end());
  py::array_t<double> out(shape);
  const py::ssize_t blocks = in.size() / in_size;
  const double* src = in.data();
  double* dst = out.mutable_data();
  for (py::ssize_t b = 0; b < blocks; ++b) fn(src + b * in_size, dst + b * out_size);
  return out;
}

// Row-major 3x3 blocks as the library's (column-major) Eigen matrices.
Eigen::Matrix3d read_matrix(const double* p) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(p);
}
void write_matrix(const Eigen::Matrix3d& r, double* p) {
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{p} = r;
}
void write_vector(const Eigen::Vector3d& v, double* p) { Eigen::Map<Eigen::Vector3d>{p} = v; }

kinematics::EulerOrder parse_order(const std::string& name) {
  using kinematics::EulerOrder;
  for (EulerOrder o : {EulerOrder::kXyz, EulerOrder::kXzy, EulerOrder::kYxz, EulerOrder::kYzx,
                       EulerOrder::kZxy, EulerOrder::kZyx}) {
    if (kinematics::euler_order_name(o) == name) return o;
  }
  throw Error(ErrorKind::kInvalidArgument,
              "Euler order \"" + name + "\": expected XYZ, XZY, YXZ, YZX, ZXY or ZYX");
}

void bind_rotations(py::module_& m) {
  m.def(
      "expmap_to_rotmat",
      [](const DoubleArray& r) {
        return map_blocks(r, {3}, {3, 3}, "expmap_to_rotmat", "r", [](const double* a, double* b) {
          write_matrix(kinematics::expmap_to_rotmat(Eigen::Vector3d(a[0], a[1], a[2])), b);
        });
      },
      "r"_a, "Rodrigues: [..., 3] rotation vectors (radians) -> [..., 3, 3] (R v rotates v).");
  m.def(
      "rotmat_to_expmap",
      [](const DoubleArray& rot) {
        return map_blocks(rot, {3, 3}, {3}, "rotmat_to_expmap", "R",
                          [](const double* a, double* b) {
                            write_vector(kinematics::rotmat_to_expmap(read_matrix(a)), b);
                          });
      },
      "R"_a, "[..., 3, 3] -> [..., 3] rotation vectors, angle in [0, pi].");
  m.def(
      "expmap_to_quat",
      [](const DoubleArray& r) {
        return map_blocks(r, {3}, {4}, "expmap_to_quat", "r", [](const double* a, double* b) {
          const Eigen::Quaterniond q =
              kinematics::expmap_to_quat(Eigen::Vector3d(a[0], a[1], a[2]));
          b[0] = q.w();
          b[1] = q.x();
          b[2] = q.y();
          b[3] = q.z();
        });
      },
      "r"_a, "[..., 3] -> [..., 4] unit quaternions (w, x, y, z).");
  m.def(
      "quat_to_expmap",
      [](const DoubleArray& q) {
        return map_blocks(q, {4}, {3}, "quat_to_expmap", "q", [](const double* a, double* b) {
          write_vector(kinematics::quat_to_expmap(Eigen::Quaterniond(a[0], a[1], a[2], a[3])), b);
        });
      },
      "q"_a, "[..., 4] quaternions (w, x, y, z) -> [..., 3] rotation vectors.");
  m.def(
      "euler_to_rotmat",
      [](const DoubleArray& angles, const std::string& order) {
        const kinematics::EulerOrder o = parse_order(order);
        return map_blocks(
            angles, {3}, {3, 3}, "euler_to_rotmat", "angles", [o](const double* a, double* b) {
              write_matrix(kinematics::euler_to_rotmat(Eigen::Vector3d(a[0], a[1], a[2]), o), b);
            });
      },
      "angles"_a, "order"_a = "ZYX",
      "[..., 3] Tait-Bryan angles (radians) -> [..., 3, 3]; 'ZYX' is Rz(e0) Ry(e1) Rx(e2), as a "
      "BVH channel list Zrotation Yrotation Xrotation composes.");
  m.def(
      "rotmat_to_euler",
      [](const DoubleArray& rot, const std::string& order) {
        const kinematics::EulerOrder o = parse_order(order);
        return map_blocks(rot, {3, 3}, {3}, "rotmat_to_euler", "R",
                          [o](const double* a, double* b) {
                            write_vector(kinematics::rotmat_to_euler(read_matrix(a), o), b);
                          });
      },
      "R"_a, "order"_a = "ZYX", "[..., 3, 3] -> [..., 3] angles, the middle one in [-pi/2, pi/2].");
}

void bind_skeleton(py::module_& m) {
  static const std::array<std::string, 3> kSides = {"centre", "left", "right"};
  py::class_<kinematics::Skeleton>(
      m, "Skeleton",
      "A kinematic tree: names, parents (each before its children; -1 for the root), rest-pose "
      "bone offsets parent -> joint in mm, and a side per joint (centre, left, right).")
      .def(py::init([](const std::vector<std::string>& names, const std::vector<Index>& parents,
                       const DoubleArray& offsets, std::optional<std::vector<std::string>> sides) {
             const std::vector<Eigen::Vector3d> o = to_joints(offsets, "Skeleton", "offsets");
             ERD_CHECK(parents.size() == names.size() && o.size() == names.size() &&
                           (!sides || sides->size() == names.size()),
                       ErrorKind::kShape, "Skeleton: ", names.size(), " names, ", parents.size(),
                       " parents, ", o.size(), " offsets",
                       sides ? ", " + std::to_string(sides->size()) + " sides" : std::string(),
                       "; expected one of each per joint");
             std::vector<kinematics::Joint> joints;
             for (std::size_t j = 0; j < names.size(); ++j) {
               const std::string side = sides ? (*sides)[j] : "centre";
               const auto k = std::find(kSides.begin(), kSides.end(), side);
               ERD_CHECK(k != kSides.end(), ErrorKind::kInvalidArgument, "Skeleton: joint ", j,
                         " has side \"", side, "\"; expected centre, left or right");
               joints.push_back(
                   {names[j], parents[j], o[j], static_cast<kinematics::Side>(k - kSides.begin())});
             }
             return kinematics::Skeleton(std::move(joints));
           }),
           "names"_a, "parents"_a, "offsets"_a, "sides"_a = py::none())
      .def("__len__", &kinematics::Skeleton::size)
      .def_property_readonly("names",
                             [](const kinematics::Skeleton& s) {
                               std::vector<std::string> out;
                               for (const auto& j : s.joints()) out.push_back(j.name);
                               return out;
                             })
      .def_property_readonly("parents",
                             [](const kinematics::Skeleton& s) {
                               std::vector<Index> out;
                               for (const auto& j : s.joints()) out.push_back(j.parent);
                               return out;
                             })
      .def_property_readonly("offsets",
                             [](const kinematics::Skeleton& s) {
                               std::vector<Eigen::Vector3d> out;
                               for (const auto& j : s.joints()) out.push_back(j.offset);
                               return from_joints(out);
                             })
      .def_property_readonly("sides",
                             [](const kinematics::Skeleton& s) {
                               std::vector<std::string> out;
                               for (const auto& j : s.joints())
                                 out.push_back(kSides[static_cast<std::size_t>(j.side)]);
                               return out;
                             })
      .def("find", &kinematics::Skeleton::find, "name"_a);
  m.def("h36m_skeleton", &kinematics::h36m_skeleton, py::return_value_policy::reference,
        "The 32-joint Human3.6M skeleton of the exp-map release (+y up, facing +z).");

  m.def(
      "joint_positions",
      [](const FloatArray& frames, const kinematics::Skeleton* skeleton, const std::string& root) {
        ERD_CHECK(root == "relative" || root == "global", ErrorKind::kInvalidArgument,
                  "joint_positions: root \"", root, "\"; expected relative or global");
        const Frames f = to_frames(frames, "joint_positions", "frames");
        const kinematics::Skeleton& s = skeleton_or_h36m(skeleton);
        const auto J = static_cast<std::size_t>(s.size());
        std::vector<double> out;
        {
          py::gil_scoped_release release;
          if (root == "global") {
            const Frames p = kinematics::global_joint_positions(s, f);
            out.assign(p.values().begin(), p.values().end());
          } else {
            out.reserve(static_cast<std::size_t>(f.rows()) * J * 3);
            for (Index t = 0; t < f.rows(); ++t) {
              for (const auto& q : kinematics::joint_positions_root_relative(s, f.row(t)))
                out.insert(out.end(), {q.x(), q.y(), q.z()});
            }
          }
        }
        return from_vector(std::move(out), {static_cast<py::ssize_t>(f.rows()),
                                            static_cast<py::ssize_t>(J), py::ssize_t{3}});
      },
      "frames"_a, "skeleton"_a = py::none(), "root"_a = "relative",
      "Forward kinematics: [T, 3 + 3J] exp-map frames -> float64 [T, J, 3] positions (mm). "
      "relative: dims 0-5 ignored (the pose the metrics see); global: on the root trajectory "
      "integrated from the per-frame increments from the first frame (at a 25 fps stream kept "
      "from 50 fps data each increment is one raw step: double dims 0-5 for the true speed).");
}

void bind_bvh(py::module_& m) {
  static const std::array<std::string, 6> kChannels = {"Xposition", "Yposition", "Zposition",
                                                       "Xrotation", "Yrotation", "Zrotation"};
  py::class_<io::Bvh>(m, "Bvh",
                      "A BVH file: nodes (depth-first, End Sites included) and channel values.")
      .def_readonly("frames", &io::Bvh::frames)
      .def_readonly("frame_time", &io::Bvh::frame_time, "seconds per frame")
      .def_readonly("channels", &io::Bvh::channels, "values per frame")
      .def_readonly("warnings", &io::Bvh::warnings)
      .def_property_readonly(
          "nodes",
          [](const io::Bvh& b) {
            py::list out;
            for (const io::BvhNode& n : b.nodes) {
              std::vector<std::string> channels;
              for (io::BvhChannel c : n.channels)
                channels.push_back(kChannels[static_cast<std::size_t>(c)]);
              out.append(py::dict("name"_a = n.name, "parent"_a = n.parent,
                                  "offset"_a = from_joints({n.offset}).attr("reshape")(3),
                                  "channels"_a = channels, "end_site"_a = n.end_site,
                                  "first_value"_a = n.first_value));
            }
            return out;
          })
      .def_property_readonly(
          "values",
          [](const py::object& self) {
            // A read-only view: the values stay the Bvh's.
            const io::Bvh& b = self.cast<const io::Bvh&>();
            py::array_t<double> out(
                {static_cast<py::ssize_t>(b.frames), static_cast<py::ssize_t>(b.channels)},
                b.values.data(), self);
            out.attr("setflags")("write"_a = false);
            return out;
          },
          "float64 [frames, channels] (angles in degrees, as in the file)")
      .def(
          "positions",
          [](const io::Bvh& b, Index frame) {
            ERD_CHECK(frame >= 0 && frame < b.frames, ErrorKind::kInvalidArgument,
                      "Bvh.positions: frame ", frame, " outside [0, ", b.frames, ")");
            return from_joints(io::bvh_positions(b, frame));
          },
          "frame"_a, "World positions of every node at one frame, float64 [nodes, 3].")
      .def(
          "to_motion",
          [](const io::Bvh& b, double fps, double scale) {
            std::optional<io::BvhMotion> motion;
            {
              py::gil_scoped_release release;
              motion.emplace(io::bvh_to_motion(b, {fps, scale}));
            }
            return py::make_tuple(from_frames(std::move(motion->frames)),
                                  py::cast(std::move(motion->skeleton)), motion->fps);
          },
          "fps"_a = 0.0, "scale"_a = 1.0,
          "(frames [T, 3 + 3 * nodes] float32, Skeleton, fps): the file as exp-map motion in the "
          "Human3.6M layout, resampled to fps (0 keeps the file's), offsets times scale.")
      .def("text", &io::format_bvh, "The file's text in erd's writer rules.")
      .def(
          "write",
          [](const io::Bvh& b, const std::filesystem::path& path) {
            io::write_file_atomic(path, io::format_bvh(b));
          },
          "path"_a);
  m.def(
      "read_bvh",
      [](const std::filesystem::path& path) {
        py::gil_scoped_release release;
        return io::read_bvh(path);
      },
      "path"_a);
  m.def("parse_bvh", &io::parse_bvh, "text"_a, "source"_a = "<string>",
        "A BVH file's text; errors name `source` and the line.");
  const auto to_bvh = [](const FloatArray& frames, const kinematics::Skeleton* skeleton, double fps,
                         double root_steps, bool lift, double scale) {
    const Frames f = to_frames(frames, "motion_to_bvh", "frames");
    const io::H36mBvhOptions options{fps, lift, scale, root_steps};
    py::gil_scoped_release release;
    return skeleton ? io::motion_to_bvh(*skeleton, f, options) : io::h36m_to_bvh(f, options);
  };
  m.def("motion_to_bvh", to_bvh, "frames"_a, "skeleton"_a = py::none(), "fps"_a = 50.0,
        "root_steps"_a = 1.0, "lift"_a = true, "scale"_a = 1.0,
        "Exp-map frames as a Bvh: Human3.6M's 25-joint hierarchy (skeleton None, 99 dims) or "
        "any skeleton's. fps: the frames' rate; root_steps: raw steps each root increment "
        "stands for (2 for a 25 fps stream kept from 50 fps data, e.g. a model's predictions); "
        "lift: the lowest joint over the clip at y = 0; scale: 0.001 for metres.");
  m.def(
      "write_bvh",
      [to_bvh](const std::filesystem::path& path, const FloatArray& frames,
               const kinematics::Skeleton* skeleton, double fps, double root_steps, bool lift,
               double scale) {
        const io::Bvh b = to_bvh(frames, skeleton, fps, root_steps, lift, scale);
        io::write_file_atomic(path, io::format_bvh(b));
      },
      "path"_a, "frames"_a, "skeleton"_a = py::none(), "fps"_a = 50.0, "root_steps"_a = 1.0,
      "lift"_a = true, "scale"_a = 1.0, "motion_to_bvh(...) written to path.");
}

// Several images of one size, [n, height, width, 3] or a sequence of [height, width, 3].
std::vector<io::Image> to_images(const py::object& frames, std::string_view where) {
  std::vector<io::Image> out;
  for (const py::handle f : frames) out.push_back(to_image(f.cast<ByteArray>(), where, "a frame"));
  return out;
}

void bind_images(py::module_& m) {
  m.def(
      "read_png", [](const std::filesystem::path& path) { return from_image(io::read_png(path)); },
      "path"_a);
  m.def(
      "write_png",
      [](const std::filesystem::path& path, const ByteArray& image) {
        const io::Image img = to_image(image, "write_png", "image");
        py::gil_scoped_release release;
        io::write_png(path, img);
      },
      "path"_a, "image"_a);
  m.def(
      "write_gif",
      [](const std::filesystem::path& path, const py::object& frames, int delay_cs) {
        const std::vector<io::Image> images = to_images(frames, "write_gif");
        py::gil_scoped_release release;
        io::write_gif(path, images, delay_cs);
      },
      "path"_a, "frames"_a, "delay_cs"_a = 4,
      "An animated GIF, looping, delay_cs hundredths of a second a frame (4: 25 fps).");
  m.def(
      "write_mp4",
      [](const std::filesystem::path& path, const py::object& frames, double fps) {
        const std::vector<io::Image> images = to_images(frames, "write_mp4");
        py::gil_scoped_release release;
        io::write_mp4(path, images, fps);
      },
      "path"_a, "frames"_a, "fps"_a = 25.0, "H.264 MP4 through Debian's ffmpeg.");
  m.def(
      "draw_text",
      [](py::array_t<std::uint8_t, py::array::c_style> image, Index x, Index y,
         const std::string& text, std::array<int, 3> color, Index scale) {
        io::Image img = to_image(image, "draw_text", "image");
        render::draw_text(img, x, y, text,
                          {static_cast<std::uint8_t>(color[0]), static_cast<std::uint8_t>(color[1]),
                           static_cast<std::uint8_t>(color[2])},
                          scale);
        std::copy_n(reinterpret_cast<const std::uint8_t*>(img.pixels().data()), image.size(),
                    image.mutable_data());
      },
      py::arg("image").noconvert(), "x"_a, "y"_a, "text"_a,
      "color"_a = std::array<int, 3>{60, 60, 60}, "scale"_a = 2,
      "Draws text into image (uint8 [h, w, 3], C order) in place, top-left at (x, y).");
}

io::Rgb rgb(const std::array<int, 3>& c) {
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
          static_cast<std::uint8_t>(c[2])};
}
using Colours = std::array<std::array<int, 3>, 3>;  // left, right, centre

// [J, 3] -> one pose, [N, J, 3] -> N poses.
std::vector<std::vector<Eigen::Vector3d>> to_poses(const DoubleArray& a, std::string_view where,
                                                   std::string_view what) {
  ERD_CHECK((a.ndim() == 2 || a.ndim() == 3) && a.shape(a.ndim() - 1) == 3, ErrorKind::kShape,
            where, ": ", what, " has shape ", shape_string(a),
            ", expected [joints, 3] or [frames, joints, 3]");
  const py::ssize_t n = a.ndim() == 2 ? 1 : a.shape(0), joints = a.shape(a.ndim() - 2);
  std::vector<std::vector<Eigen::Vector3d>> out(static_cast<std::size_t>(n));
  const double* p = a.data();
  for (auto& pose : out) {
    for (py::ssize_t j = 0; j < joints; ++j, p += 3) pose.emplace_back(p[0], p[1], p[2]);
  }
  return out;
}

// Shifts every pose so the lowest joint over all of them stands on the ground (y = 0), as
// erd render does: root-relative poses have the hips at y = 0 and the feet below it.
void lift_all(std::vector<std::vector<Eigen::Vector3d>*> sets) {
  double lowest = 0.0;
  for (const auto* s : sets)
    for (const auto& q : *s) lowest = std::min(lowest, q.y());
  for (auto* s : sets)
    for (auto& q : *s) q.y() -= lowest;
}

void bind_render(py::module_& m) {
  py::class_<render::Camera>(m, "Camera",
                             "A perspective camera: eye and target (mm), focal "
                             "length in pixels.")
      .def(py::init([](const std::array<double, 3>& eye, const std::array<double, 3>& target,
                       double focal_px) {
             return render::Camera{
                 {eye[0], eye[1], eye[2]}, {target[0], target[1], target[2]}, focal_px};
           }),
           "eye"_a, "target"_a, "focal_px"_a)
      .def_property_readonly("eye",
                             [](const render::Camera& c) {
                               return std::array<double, 3>{c.eye.x(), c.eye.y(), c.eye.z()};
                             })
      .def_property_readonly(
          "target",
          [](const render::Camera& c) {
            return std::array<double, 3>{c.target.x(), c.target.y(), c.target.z()};
          })
      .def_readonly("focal_px", &render::Camera::focal_px);

  m.def(
      "camera_for",
      [](const DoubleArray& poses, Index width, Index height, bool lift) {
        std::vector<std::vector<Eigen::Vector3d>> p = to_poses(poses, "camera_for", "poses");
        if (lift) {
          std::vector<std::vector<Eigen::Vector3d>*> sets;
          for (auto& q : p) sets.push_back(&q);
          lift_all(sets);
        }
        return render::SkeletonRenderer({width, height}).camera_for(p);
      },
      "poses"_a, "width"_a = 320, "height"_a = 400, "lift"_a = true,
      "The camera render() uses for these poses: 4 m in front of (+z) and 1 m above their "
      "centre.");

  m.def(
      "render",
      [](const DoubleArray& poses, std::optional<DoubleArray> ghost,
         const kinematics::Skeleton* skeleton, std::optional<render::Camera> camera, Index width,
         Index height, std::optional<Colours> palette, Colours ghost_palette, double limb_radius_mm,
         std::array<int, 3> background, bool ground, bool lift) {
        std::vector<std::vector<Eigen::Vector3d>> bodies = to_poses(poses, "render", "poses");
        std::vector<std::vector<Eigen::Vector3d>> ghosts;
        if (ghost) {
          ghosts = to_poses(*ghost, "render", "ghost");
          ERD_CHECK(ghosts.size() == bodies.size() && ghost->ndim() == poses.ndim(),
                    ErrorKind::kShape, "render: ghost has shape ", shape_string(*ghost),
                    ", expected that of poses, ", shape_string(poses));
        }
        const bool one = poses.ndim() == 2;
        std::vector<io::Image> images;
        {
          py::gil_scoped_release release;
          if (lift) {
            std::vector<std::vector<Eigen::Vector3d>*> sets;
            for (auto& q : bodies) sets.push_back(&q);
            for (auto& q : ghosts) sets.push_back(&q);
            lift_all(sets);
          }
          const render::SkeletonRenderer renderer(
              {width, height, limb_radius_mm, rgb(background), ground});
          std::vector<std::vector<Eigen::Vector3d>> framed = bodies;
          framed.insert(framed.end(), ghosts.begin(), ghosts.end());
          // One camera for the clip, so the body moves within a fixed frame.
          const render::Camera cam = camera.value_or(renderer.camera_for(framed));
          render::Palette colours;
          if (palette) colours = {rgb((*palette)[0]), rgb((*palette)[1]), rgb((*palette)[2])};
          const render::Palette grey{rgb(ghost_palette[0]), rgb(ghost_palette[1]),
                                     rgb(ghost_palette[2])};
          const kinematics::Skeleton& s = skeleton_or_h36m(skeleton);
          for (std::size_t k = 0; k < bodies.size(); ++k) {
            std::vector<render::Figure> figures;
            // The ghost first: where both are at the same place the body wins the z-test.
            if (ghost) figures.push_back({&ghosts[k], grey});
            figures.push_back({&bodies[k], colours});
            images.push_back(renderer.render(s, figures, cam));
          }
        }
        if (one) return py::object(from_image(std::move(images.front())));
        py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(images.size()),
                                       static_cast<py::ssize_t>(height),
                                       static_cast<py::ssize_t>(width), py::ssize_t{3}});
        for (std::size_t k = 0; k < images.size(); ++k) {
          std::copy_n(reinterpret_cast<const std::uint8_t*>(images[k].pixels().data()),
                      height * width * 3, out.mutable_data() + k * height * width * 3);
        }
        return py::object(out);
      },
      "poses"_a, "ghost"_a = py::none(), "skeleton"_a = py::none(), "camera"_a = py::none(),
      "width"_a = 320, "height"_a = 400, "palette"_a = py::none(),
      "ghost_palette"_a = Colours{{{185, 185, 190}, {185, 185, 190}, {185, 185, 190}}},
      "limb_radius_mm"_a = 28.0, "background"_a = std::array<int, 3>{250, 250, 250},
      "ground"_a = true, "lift"_a = true,
      "Draws poses ([J, 3] -> uint8 [height, width, 3]; [N, J, 3] -> [N, height, width, 3], "
      "one camera for all) as shaded limbs on a checkered ground: the body's left in blue, its "
      "right in red unless palette gives (left, right, centre) RGB; ghost (same shape) is drawn "
      "in grey in the same images (erd render --overlay). lift: the lowest joint stands at "
      "y = 0; camera: default camera_for(poses and ghost).");
  m.def("text_width", &render::text_width, "text"_a, "scale"_a = 2);
}

}  // namespace

void bind_motion(py::module_& m) {
  bind_rotations(m);
  bind_skeleton(m);
  bind_bvh(m);
  bind_images(m);
  bind_render(m);
}

}  // namespace erd::python
