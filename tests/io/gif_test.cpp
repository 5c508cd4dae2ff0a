#include "erd/io/gif.h"

#include <random>

#include <gtest/gtest.h>

namespace erd::io {
namespace {

// A plain GIF LZW decoder (the textbook algorithm) to check what the writer wrote.
std::vector<std::uint8_t> decode_frame(const std::string& g, std::size_t& pos) {
  const int min_code = static_cast<unsigned char>(g[pos++]);
  std::string data;
  for (int n; (n = static_cast<unsigned char>(g[pos++])) != 0; pos += static_cast<std::size_t>(n))
    data.append(g, pos, n);
  const int clear = 1 << min_code, stop = clear + 1;
  std::vector<std::vector<std::uint8_t>> dict;
  auto reset = [&] {
    dict.assign(static_cast<std::size_t>(clear + 2), {});
    for (int i = 0; i < clear; ++i)
      dict[static_cast<std::size_t>(i)] = {static_cast<std::uint8_t>(i)};
  };
  reset();
  int width = min_code + 1;
  std::size_t bitpos = 0;
  auto read = [&] {
    int code = 0;
    for (int b = 0; b < width; ++b, ++bitpos) {
      if ((static_cast<unsigned char>(data[bitpos / 8]) >> (bitpos % 8)) & 1) code |= 1 << b;
    }
    return code;
  };
  std::vector<std::uint8_t> out, prev;
  for (;;) {
    const int code = read();
    if (code == clear) {
      reset();
      width = min_code + 1;
      prev.clear();
      continue;
    }
    if (code == stop) break;
    std::vector<std::uint8_t> entry;
    if (code < static_cast<int>(dict.size())) {
      entry = dict[static_cast<std::size_t>(code)];
    } else {
      entry = prev;
      entry.push_back(prev[0]);
    }
    out.insert(out.end(), entry.begin(), entry.end());
    if (!prev.empty() && dict.size() < 4096) {
      auto e = prev;
      e.push_back(entry[0]);
      dict.push_back(e);
      if (static_cast<int>(dict.size()) == (1 << width) && width < 12) ++width;
    }
    prev = entry;
  }
  return out;
}

TEST(Gif, FramesDecodeToTheirPaletteIndices) {
  std::mt19937 gen(1);
  std::vector<Image> frames;
  for (int f = 0; f < 3; ++f) {
    Image img(97, 61);
    for (Index y = 0; y < img.height(); ++y) {
      for (Index x = 0; x < img.width(); ++x) {
        // Runs and noise: long repeats exercise the dictionary, noise its resets.
        img.at(x, y) = (x / 7 + f) % 3 == 0 ? Rgb{250, 250, 250}
                                            : Rgb{static_cast<std::uint8_t>(gen()),
                                                  static_cast<std::uint8_t>(gen()), 40};
      }
    }
    frames.push_back(img);
  }
  const std::string g = encode_gif(frames, 4);
  EXPECT_EQ(g.substr(0, 6), "GIF89a");
  EXPECT_EQ(g.back(), '\x3B');
  std::size_t pos = 13 + 3 * 256 + 19;  // header, palette, NETSCAPE loop block
  for (const Image& img : frames) {
    ASSERT_EQ(static_cast<unsigned char>(g[pos]), 0x21u);
    pos += 8;   // graphic control extension
    pos += 10;  // image descriptor
    const auto idx = decode_frame(g, pos);
    ASSERT_EQ(idx.size(), img.pixels().size());
    for (std::size_t i = 0; i < idx.size(); ++i)
      ASSERT_EQ(idx[i], gif_palette_index(img.pixels()[i])) << i;
  }
}

TEST(Gif, PaletteKeepsGreysAndPrimariesClose) {
  for (const Rgb c :
       {Rgb{250, 250, 250}, Rgb{0, 0, 0}, Rgb{128, 128, 128}, Rgb{210, 50, 40}, Rgb{40, 90, 200}}) {
    const Rgb p = gif_palette_colour(gif_palette_index(c));
    EXPECT_LE(std::abs(p.r - c.r) + std::abs(p.g - c.g) + std::abs(p.b - c.b), 90)
        << int(c.r) << "," << int(c.g);
  }
}

}  // namespace
}  // namespace erd::io
