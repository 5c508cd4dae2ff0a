#include "erd/io/gif.h"

#include <cmath>
#include <unordered_map>

#include "erd/core/error.h"
#include "erd/io/atomic_file.h"

namespace erd::io {
namespace {

constexpr int kR = 6, kG = 7, kB = 6;  // 252 colours; indices 252..255 are greys

int level(std::uint8_t v, int levels) { return (v * (levels - 1) + 127) / 255; }

void put16(std::string& out, int v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}

// Variable-length LZW of GIF (codes of 9 to 12 bits with an 8-bit minimum code size),
// written as data sub-blocks of at most 255 bytes.
void lzw(std::string& out, const std::vector<std::uint8_t>& indices) {
  constexpr int kMinCode = 8;
  const int clear = 1 << kMinCode, stop = clear + 1;
  std::string packed;
  std::uint32_t bits = 0;
  int nbits = 0;
  int width = kMinCode + 1;
  auto emit = [&](int code) {
    bits |= static_cast<std::uint32_t>(code) << nbits;
    nbits += width;
    while (nbits >= 8) {
      packed += static_cast<char>(bits & 0xff);
      bits >>= 8;
      nbits -= 8;
    }
  };
  std::unordered_map<std::uint32_t, int> table;  // (prefix code << 8 | byte) -> code
  int next = stop + 1;
  emit(clear);
  int prefix = -1;
  for (std::uint8_t byte : indices) {
    if (prefix < 0) {
      prefix = byte;
      continue;
    }
    const std::uint32_t key = (static_cast<std::uint32_t>(prefix) << 8) | byte;
    if (const auto it = table.find(key); it != table.end()) {
      prefix = it->second;
      continue;
    }
    emit(prefix);
    if (next < 4096) {
      table[key] = next++;
      // The decoder widens one code later than the encoder adds it.
      if (next > (1 << width) && width < 12) ++width;
    } else {
      emit(clear);
      table.clear();
      next = stop + 1;
      width = kMinCode + 1;
    }
    prefix = byte;
  }
  if (prefix >= 0) emit(prefix);
  // The decoder adds one last entry on reading that code and may widen before the stop code.
  if (next == (1 << width) && width < 12) ++width;
  emit(stop);
  if (nbits > 0) packed += static_cast<char>(bits & 0xff);
  out += static_cast<char>(kMinCode);
  for (std::size_t at = 0; at < packed.size(); at += 255) {
    const std::size_t n = std::min<std::size_t>(255, packed.size() - at);
    out += static_cast<char>(n);
    out.append(packed, at, n);
  }
  out += '\0';
}

}  // namespace

std::uint8_t gif_palette_index(Rgb c) {
  if (c.r == c.g && c.g == c.b) {
    // Exact greys go to the nearest of the cube's greys or the 4 extra ones.
    static const std::uint8_t extra[4] = {64, 128, 192, 224};
    int best = 0, err = 1 << 30;
    for (int k = 0; k < 4; ++k) {
      const int e = std::abs(static_cast<int>(c.r) - extra[k]);
      if (e < err) err = e, best = 252 + k;
    }
    const int cube = level(c.r, kR) * kG * kB + level(c.g, kG) * kB + level(c.b, kB);
    const Rgb cc = gif_palette_colour(static_cast<std::uint8_t>(cube));
    const int ce = std::abs(static_cast<int>(cc.r) - c.r) + std::abs(static_cast<int>(cc.g) - c.g) +
                   std::abs(static_cast<int>(cc.b) - c.b);
    return static_cast<std::uint8_t>(3 * err < ce ? best : cube);
  }
  return static_cast<std::uint8_t>(level(c.r, kR) * kG * kB + level(c.g, kG) * kB + level(c.b, kB));
}

Rgb gif_palette_colour(std::uint8_t index) {
  if (index >= 252) {
    static const std::uint8_t extra[4] = {64, 128, 192, 224};
    const std::uint8_t v = extra[index - 252];
    return {v, v, v};
  }
  const int r = index / (kG * kB), g = (index / kB) % kG, b = index % kB;
  return {static_cast<std::uint8_t>(r * 255 / (kR - 1)),
          static_cast<std::uint8_t>(g * 255 / (kG - 1)),
          static_cast<std::uint8_t>(b * 255 / (kB - 1))};
}

std::string encode_gif(const std::vector<Image>& frames, int delay) {
  ERD_CHECK(!frames.empty(), ErrorKind::kInvalidArgument, "GIF: no frames");
  const Index W = frames[0].width(), H = frames[0].height();
  ERD_CHECK(W > 0 && H > 0 && W < 65536 && H < 65536, ErrorKind::kInvalidArgument, "GIF: bad size ",
            W, "x", H);
  std::string out = "GIF89a";
  put16(out, static_cast<int>(W));
  put16(out, static_cast<int>(H));
  out += static_cast<char>(0xF7);  // global colour table of 256 entries
  out += '\0';
  out += '\0';
  for (int i = 0; i < 256; ++i) {
    const Rgb c = gif_palette_colour(static_cast<std::uint8_t>(i));
    out += static_cast<char>(c.r);
    out += static_cast<char>(c.g);
    out += static_cast<char>(c.b);
  }
  out += "\x21\xFF\x0BNETSCAPE2.0\x03\x01";  // loop forever
  out += std::string("\0\0\0", 3);
  for (const Image& f : frames) {
    ERD_CHECK(f.width() == W && f.height() == H, ErrorKind::kShape, "GIF: frames differ in size");
    out += "\x21\xF9\x04";
    out += '\0';
    put16(out, delay);
    out += '\0';
    out += '\0';
    out += '\x2C';
    put16(out, 0);
    put16(out, 0);
    put16(out, static_cast<int>(W));
    put16(out, static_cast<int>(H));
    out += '\0';
    std::vector<std::uint8_t> indices;
    indices.reserve(static_cast<std::size_t>(W * H));
    for (const Rgb& p : f.pixels()) indices.push_back(gif_palette_index(p));
    lzw(out, indices);
  }
  out += '\x3B';
  return out;
}

void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames, int delay) {
  write_file_atomic(path, encode_gif(frames, delay));
}

}  // namespace erd::io
