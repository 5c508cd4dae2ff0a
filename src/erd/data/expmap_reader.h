// File: data/expmap_reader.h
//
// Reader for exp-map motion text: one frame per line, comma-separated decimals (99 per
// line in the Human3.6M release, 7 decimals, 50 fps; docs/spec/protocol.md 1.1). Files may be plain
// (`X.txt`) or zstd-compressed (`X.txt.zst`). Parsing is strict: a wrong column count, a
// token that is not a decimal number, NaN or Inf, an empty file or a truncated last line
// throws kParse with the file, the 1-based line and what was expected, e.g.
//   S5/walking_1.txt:12: expected 99 comma-separated values, got 98
// Numbers are parsed to the nearest double and then rounded to float, as the reference's
// float32 loader does. Lines may end in "\n" or "\r\n"; trailing blank lines are ignored.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "erd/core/frames.h"

namespace erd::data {

// cols < 0: take the column count from the first line.
Frames parse_expmap_text(std::string_view text, std::string_view source_name, Index cols = 99);

// The largest text a zstd file may decompress to (the biggest Human3.6M file is ~10 MB): a
// bound on memory for files from anywhere, zip bombs included.
inline constexpr std::size_t kMaxTextBytes = std::size_t{1} << 30;

// Bytes in an uninitialised buffer (decompressed text is parsed once; zero-filling it
// first would cost a tenth of the parse).
struct TextBuffer {
  std::unique_ptr<char[]> data;
  std::size_t size = 0;
  std::string_view view() const { return {data.get(), size}; }
};

// The concatenated frames of a zstd stream; kParse (naming source_name) for anything that
// is not complete zstd data or would exceed max_bytes (the fuzz target uses a smaller limit,
// so that its time goes to our code rather than to expanding zip bombs).
TextBuffer decompress_zstd(std::string_view compressed, std::string_view source_name,
                           std::size_t max_bytes = kMaxTextBytes);

// The whole file as text; `.zst` files are decompressed. Throws kNotFound / kIo / kParse.
std::string read_text_file(const std::filesystem::path& path);

Frames read_expmap_file(const std::filesystem::path& path, Index cols = 99);

}  // namespace erd::data
