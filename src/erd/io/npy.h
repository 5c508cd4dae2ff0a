// File: io/npy.h
//
// numpy's array files, so that programs in any language exchange arrays with erd without a
// converter: `.npy` (numpy's `format.py`, NEP 1: the magic "\x93NUMPY", a version byte pair,
// a little-endian header length of 2 bytes in version 1.0 and 4 in 2.0 and 3.0, a Python
// dict literal with 'descr', 'fortran_order' and 'shape', then the raw data) and `.npz` (a
// zip archive of `.npy` members, stored as np.savez writes it or deflated as
// np.savez_compressed does; zip64 records, which np.savez always writes, are read).
//
// Only what erd exchanges is accepted: little-endian float32 ('<f4') and float64 ('<f8') in
// C order, any rank (an empty shape is a scalar with one value). Every other file is a
// kParse error naming the file (and the member of an .npz) and what was expected, so that a
// big-endian, Fortran-order or integer array is refused instead of misread.
//
// The writer produces np.save's bytes exactly (version 1.0 unless the header needs 2.0) and
// stored (uncompressed) .npz archives without zip64 records, so each member is at most 4 GiB;
// both replace the target atomically (io/atomic_file.h).
//
//   io::write_npz("p.npz", {{"walking", io::NpyArray::from_f32({8, 50, 99}, values)}});
//   const std::vector<io::NpzMember> m = io::read_npz("p.npz");   // m[0].name == "walking"
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "erd/core/types.h"

namespace erd::io {

enum class NpyDtype { kFloat32, kFloat64 };

// One array, values in C order (last index fastest). Exactly one of f32 / f64 holds them,
// the one `dtype` names.
struct NpyArray {
  NpyDtype dtype = NpyDtype::kFloat32;
  std::vector<Index> shape;
  std::vector<float> f32;
  std::vector<double> f64;

  // Throw kInvalidArgument for a negative dimension and kShape when values.size() is not the
  // product of `shape`.
  static NpyArray from_f32(std::vector<Index> shape, std::vector<float> values);
  static NpyArray from_f64(std::vector<Index> shape, std::vector<double> values);
  Index size() const;  // the product of shape (1 for a scalar)
  // "[8, 50, 99]", as messages print a shape.
  std::string shape_string() const;
};

// An .npz member: `name` without the ".npy" that the archive adds (np.load's keys).
struct NpzMember {
  std::string name;
  NpyArray array;
};

// `source` names the bytes in errors (the file, or "file.npz: member walking.npy").
std::string encode_npy(const NpyArray& array);
NpyArray decode_npy(std::string_view bytes, const std::string& source);
void write_npy(const std::filesystem::path& path, const NpyArray& array);
NpyArray read_npy(const std::filesystem::path& path);

// Member names must be unique and non-empty; the order is kept.
std::string encode_npz(const std::vector<NpzMember>& members);
std::vector<NpzMember> decode_npz(std::string_view bytes, const std::string& source);
void write_npz(const std::filesystem::path& path, const std::vector<NpzMember>& members);
std::vector<NpzMember> read_npz(const std::filesystem::path& path);

}  // namespace erd::io
