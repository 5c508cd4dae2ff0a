// File: io/image.h
//
// An 8-bit RGB image (row-major, top row first) and its PNG file form (libpng). Renders,
// plots and video frames are Images.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "erd/core/types.h"

namespace erd::io {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

class Image {
 public:
  Image() = default;
  Image(Index width, Index height, Rgb fill = {255, 255, 255});

  Index width() const { return width_; }
  Index height() const { return height_; }
  Rgb& at(Index x, Index y) { return pixels_[static_cast<std::size_t>(y * width_ + x)]; }
  const Rgb& at(Index x, Index y) const {
    return pixels_[static_cast<std::size_t>(y * width_ + x)];
  }
  const std::vector<Rgb>& pixels() const { return pixels_; }

  // Copies `other` with its top-left corner at (x, y), clipped to this image.
  void paste(const Image& other, Index x, Index y);

 private:
  Index width_ = 0, height_ = 0;
  std::vector<Rgb> pixels_;
};

// Writes atomically; throws kIo.
void write_png(const std::filesystem::path& path, const Image& image);
// Throws kNotFound, kIo, or kParse for a file that is not an 8-bit RGB/RGBA/grey PNG.
Image read_png(const std::filesystem::path& path);

}  // namespace erd::io
