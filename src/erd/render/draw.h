// File: render/draw.h
//
// Pixel drawing on an io::Image for plots and figure sheets: lines of a given thickness
// (optionally dashed, 8 on and 6 off, the phase carried across the segments of a polyline)
// and filled discs. Everything is clipped to the image.
#pragma once

#include "erd/core/types.h"
#include "erd/io/image.h"

namespace erd::render {

void draw_line(io::Image& img, double x0, double y0, double x1, double y1, io::Rgb c,
               Index thickness, bool dashed, double& dash_phase);
inline void draw_line(io::Image& img, double x0, double y0, double x1, double y1, io::Rgb c,
                      Index thickness = 1) {
  double phase = 0.0;
  draw_line(img, x0, y0, x1, y1, c, thickness, false, phase);
}
void draw_disc(io::Image& img, double x, double y, double radius, io::Rgb c);

}  // namespace erd::render
