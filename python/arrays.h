// File: python/arrays.h
//
// What the two files of the Python module (docs/python.md) share: numpy arrays to and from
// the library's types (Frames, joint positions, Images). An array of the wrong rank or size is
// refused with an erd::Error of kind kShape that names the function, the argument, the shape
// found and the shape expected, the form of every other error of the library, so Python sees
// all of them as erd.Error with the same messages as the CLI.
//
// Arrays going out own what they view (a capsule holds the moved C++ value), so a result is
// never copied; arrays coming in are copied once where the library's type owns its values
// (Frames, Image), and converted to float32 / float64 / uint8 on the way when they are not.
#pragma once

#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "erd/core/error.h"
#include "erd/core/frames.h"
#include "erd/io/image.h"
#include "erd/kinematics/skeleton.h"

namespace erd::python {

namespace py = pybind11;

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// "(100, 98)", as numpy prints a shape.
inline std::string shape_string(const py::array& a) {
  std::string out = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    out += (k ? ", " : "") + std::to_string(a.shape(k));
  }
  return out + (a.ndim() == 1 ? ",)" : ")");
}

// Throws kShape unless `a` has `ndim` dimensions; `expected` says which, e.g. "[frames, 99]".
inline void check_rank(const py::array& a, py::ssize_t ndim, std::string_view where,
                       std::string_view what, std::string_view expected) {
  ERD_CHECK(a.ndim() == ndim, ErrorKind::kShape, where, ": ", what, " has shape ", shape_string(a),
            ", expected ", expected);
}

// Owns `value` for the lifetime of the arrays that view it.
template <typename T>
py::capsule owner(T* value) {
  return py::capsule(value, [](void* p) { delete static_cast<T*>(p); });
}

// [rows, cols] -> Frames; cols > 0 also fixes the width.
inline Frames to_frames(const FloatArray& a, std::string_view where, std::string_view what,
                        Index cols = -1) {
  const std::string expected =
      cols > 0 ? "[frames, " + std::to_string(cols) + "]" : std::string("[frames, dims]");
  check_rank(a, 2, where, what, expected);
  ERD_CHECK(cols <= 0 || a.shape(1) == cols, ErrorKind::kShape, where, ": ", what, " has shape ",
            shape_string(a), ", expected ", expected);
  const float* p = a.data();
  return Frames(a.shape(0), a.shape(1), FloatBuffer(p, p + a.size()));
}

// [n, rows, cols] -> n Frames.
inline std::vector<Frames> to_frames_batch(const FloatArray& a, std::string_view where,
                                           std::string_view what) {
  check_rank(a, 3, where, what, "[windows, frames, dims]");
  std::vector<Frames> out;
  const std::size_t each = static_cast<std::size_t>(a.shape(1) * a.shape(2));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    const float* p = a.data() + static_cast<std::size_t>(i) * each;
    out.emplace_back(a.shape(1), a.shape(2), FloatBuffer(p, p + each));
  }
  return out;
}

inline py::array_t<float> from_frames(Frames frames) {
  auto* held = new Frames(std::move(frames));
  const auto cols = static_cast<py::ssize_t>(held->cols());
  return py::array_t<float>(
      {static_cast<py::ssize_t>(held->rows()), cols},
      {cols * static_cast<py::ssize_t>(sizeof(float)), static_cast<py::ssize_t>(sizeof(float))},
      held->values().data(), owner(held));
}

// n Frames of one shape -> [n, rows, cols] (one copy: they are separate buffers).
inline py::array_t<float> from_frames_batch(std::span<const Frames> frames) {
  const Index rows = frames.empty() ? 0 : frames.front().rows();
  const Index cols = frames.empty() ? 0 : frames.front().cols();
  py::array_t<float> out({static_cast<py::ssize_t>(frames.size()), static_cast<py::ssize_t>(rows),
                          static_cast<py::ssize_t>(cols)});
  float* dst = out.mutable_data();
  for (const Frames& f : frames) {
    ERD_CHECK(f.rows() == rows && f.cols() == cols, ErrorKind::kInternal,
              "predictions of one batch differ in shape");
    std::memcpy(dst, f.values().data(), f.values().size() * sizeof(float));
    dst += f.values().size();
  }
  return out;
}

template <typename T>
py::array_t<T> from_vector(std::vector<T> values, std::vector<py::ssize_t> shape) {
  auto* held = new std::vector<T>(std::move(values));
  return py::array_t<T>(shape, held->data(), owner(held));
}

// [J, 3] <-> joint positions (mm).
inline std::vector<Eigen::Vector3d> to_joints(const DoubleArray& a, std::string_view where,
                                              std::string_view what) {
  check_rank(a, 2, where, what, "[joints, 3]");
  ERD_CHECK(a.shape(1) == 3, ErrorKind::kShape, where, ": ", what, " has shape ", shape_string(a),
            ", expected [joints, 3]");
  std::vector<Eigen::Vector3d> out;
  for (py::ssize_t j = 0; j < a.shape(0); ++j) out.emplace_back(a.at(j, 0), a.at(j, 1), a.at(j, 2));
  return out;
}
inline py::array_t<double> from_joints(const std::vector<Eigen::Vector3d>& joints) {
  py::array_t<double> out({static_cast<py::ssize_t>(joints.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    for (py::ssize_t k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(j), k) = joints[j][k];
  }
  return out;
}

// [height, width, 3] uint8 RGB <-> Image (Rgb is three bytes, so rows copy as they are).
static_assert(sizeof(io::Rgb) == 3);
inline io::Image to_image(const ByteArray& a, std::string_view where, std::string_view what) {
  check_rank(a, 3, where, what, "[height, width, 3] (RGB)");
  ERD_CHECK(a.shape(2) == 3 && a.shape(0) > 0 && a.shape(1) > 0, ErrorKind::kShape, where, ": ",
            what, " has shape ", shape_string(a), ", expected [height, width, 3] (RGB)");
  io::Image img(a.shape(1), a.shape(0));
  std::memcpy(&img.at(0, 0), a.data(), static_cast<std::size_t>(a.size()));
  return img;
}
inline py::array_t<std::uint8_t> from_image(io::Image image) {
  auto* held = new io::Image(std::move(image));
  auto* bytes = held->pixels().empty() ? nullptr : reinterpret_cast<std::uint8_t*>(&held->at(0, 0));
  return py::array_t<std::uint8_t>({static_cast<py::ssize_t>(held->height()),
                                    static_cast<py::ssize_t>(held->width()), py::ssize_t{3}},
                                   bytes, owner(held));
}

inline const kinematics::Skeleton& skeleton_or_h36m(const kinematics::Skeleton* skeleton) {
  return skeleton ? *skeleton : kinematics::h36m_skeleton();
}

// motion.cpp: kinematics, BVH, images and rendering.
void bind_motion(py::module_& m);

}  // namespace erd::python
