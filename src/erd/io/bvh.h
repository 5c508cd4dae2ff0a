// File: io/bvh.h
//
// BVH motion files (docs/spec/formats.md 2): a joint hierarchy with offsets and channels, then one
// line of channel values per frame. The reader is liberal (any whitespace, CR/LF, a UTF-8
// BOM, case-insensitive keywords, `End Site` with extra tokens, 0-6 channels a joint, any
// channel order, frames wrapped over lines, extra values ignored) and strict where it
// matters: every error names the file and line and says what was expected. The writer
// emits only the intersection Blender, three.js and assimp all read (docs/spec/formats.md 2.6).
//
// Semantics (2.2): a node's local transform is T(offset) R(c1) R(c2) R(c3) with the rotation
// channels in listed order, angles in degrees, column vectors; position channels replace the
// offset. World = parent world * local.
//
//   const io::Bvh bvh = io::read_bvh("walk.bvh");
//   std::vector<Eigen::Vector3d> p = io::bvh_positions(bvh, 0);   // every node, frame 0
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "erd/core/types.h"

namespace erd::io {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

struct BvhNode {
  std::string name;  // empty for End Sites
  Index parent;      // -1 for the root
  Eigen::Vector3d offset;
  std::vector<BvhChannel> channels;
  bool end_site = false;
  Index first_value = 0;  // index of its first channel within a frame
};

struct Bvh {
  std::vector<BvhNode> nodes;  // depth-first file order
  Index frames = 0;
  double frame_time = 0.0;            // seconds per frame
  Index channels = 0;                 // values per frame
  std::vector<double> values;         // [frames, channels]
  std::vector<std::string> warnings;  // non-fatal findings of the reader (extra values, ...)

  double value(Index frame, Index k) const { return values[frame * channels + k]; }
};

Bvh parse_bvh(std::string_view text, std::string_view source_name);
Bvh read_bvh(const std::filesystem::path& path);

// The text of a file in the writer rules of docs/spec/formats.md 2.6 (tabs, %.6f, one frame a
// line). Throws kInvalidArgument for names outside [A-Za-z][A-Za-z0-9_]*, duplicates, no frames, or
// a frame time below 1e-6 s.
std::string format_bvh(const Bvh& bvh);

// World positions of every node (End Sites included) at one frame.
std::vector<Eigen::Vector3d> bvh_positions(const Bvh& bvh, Index frame);

}  // namespace erd::io
