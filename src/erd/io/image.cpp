#include "erd/io/image.h"

#include <png.h>

#include <cstdio>
#include <memory>

#include "erd/core/error.h"
#include "erd/io/atomic_file.h"

namespace erd::io {

Image::Image(Index width, Index height, Rgb fill)
    : width_(width), height_(height), pixels_(static_cast<std::size_t>(width * height), fill) {
  ERD_CHECK(width >= 0 && height >= 0, ErrorKind::kInvalidArgument, "Image: negative size");
}

void Image::paste(const Image& other, Index x0, Index y0) {
  for (Index y = 0; y < other.height(); ++y) {
    for (Index x = 0; x < other.width(); ++x) {
      const Index tx = x0 + x, ty = y0 + y;
      if (tx >= 0 && ty >= 0 && tx < width_ && ty < height_) at(tx, ty) = other.at(x, y);
    }
  }
}

namespace {

void write_to_string(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}
void flush_nothing(png_structp) {}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  ERD_CHECK(image.width() > 0 && image.height() > 0, ErrorKind::kInvalidArgument,
            "write_png: empty image");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  ERD_CHECK(png && info, ErrorKind::kIo, "write_png: libpng initialisation failed");
  std::string bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error(ErrorKind::kIo, path.string() + ": PNG encoding failed");
  }
  png_set_write_fn(png, &bytes, write_to_string, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()),
               static_cast<png_uint_32>(image.height()), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (Index y = 0; y < image.height(); ++y) {
    // Rgb is three packed bytes, so a row is libpng's RGB row.
    png_write_row(png, reinterpret_cast<png_const_bytep>(&image.at(0, y)));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  write_file_atomic(path, bytes);
}

Image read_png(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.string().c_str(), "rb"),
                                                    &std::fclose);
  ERD_CHECK(f != nullptr, std::filesystem::exists(path) ? ErrorKind::kIo : ErrorKind::kNotFound,
            path.string(), ": cannot open");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  ERD_CHECK(png && info, ErrorKind::kIo, "read_png: libpng initialisation failed");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw Error(ErrorKind::kParse, path.string() + ": not a readable PNG");
  }
  png_init_io(png, f.get());
  png_read_info(png, info);
  png_set_strip_16(png);
  png_set_palette_to_rgb(png);
  png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  png_read_update_info(png, info);
  const Index w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  Image img(w, h);
  for (Index y = 0; y < h; ++y)
    png_read_row(png, reinterpret_cast<png_bytep>(&img.at(0, y)), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return img;
}

}  // namespace erd::io
