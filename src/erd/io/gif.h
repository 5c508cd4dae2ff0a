// File: io/gif.h
//
// Animated GIF (GIF89a) writer: every frame quantised to one fixed 256-colour palette
// (6 x 7 x 6 levels of red, green, blue plus 4 greys: no per-frame palette search, and
// stable colours across frames), LZW-compressed, looping forever, with a delay per frame in
// hundredths of a second (4 for 25 fps). Small, dependency-free, and every browser and
// image viewer plays it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "erd/io/image.h"

namespace erd::io {

std::string encode_gif(const std::vector<Image>& frames, int delay_centiseconds);
void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames,
               int delay_centiseconds);

// The palette index of a colour (exposed for tests) and the palette itself.
std::uint8_t gif_palette_index(Rgb c);
Rgb gif_palette_colour(std::uint8_t index);

}  // namespace erd::io
