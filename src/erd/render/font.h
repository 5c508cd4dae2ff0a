// File: render/font.h
//
// A 5x7 bitmap font for the printable ASCII characters (a box for the few without a glyph:
// $ & @ \\ ^ ` { | } ~), so that plots and figures can carry labels without a font library.
// Each glyph sits in a 6x8 cell (one column and one row of spacing), scaled by an integer;
// g, p, q and y hang two rows below the baseline.
//
//   render::draw_text(image, 10, 10, "walking, 80 ms", {0, 0, 0}, 2);
#pragma once

#include <string_view>

#include "erd/io/image.h"

namespace erd::render {

inline constexpr Index kGlyphWidth = 5, kGlyphHeight = 7, kCellWidth = 6, kCellHeight = 8;

// Pixel width and height of `text` at `scale` (no trailing spacing column).
Index text_width(std::string_view text, Index scale = 1);
inline Index text_height(Index scale = 1) { return kGlyphHeight * scale; }

// Draws `text` with its top-left corner at (x, y), clipped to the image.
void draw_text(io::Image& image, Index x, Index y, std::string_view text, io::Rgb color,
               Index scale = 1);

}  // namespace erd::render
