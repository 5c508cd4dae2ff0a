#include "erd/render/draw.h"

#include <algorithm>
#include <cmath>

namespace erd::render {

void draw_line(io::Image& img, double x0, double y0, double x1, double y1, io::Rgb c,
               Index thickness, bool dashed, double& dash_phase) {
  const double len = std::hypot(x1 - x0, y1 - y0);
  const Index steps = std::max<Index>(1, static_cast<Index>(std::ceil(len * 2)));
  for (Index k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(steps);
    const double along = dash_phase + t * len;
    if (dashed && std::fmod(along, 14.0) >= 8.0) continue;
    const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
    for (Index dy = 0; dy < thickness; ++dy) {
      for (Index dx = 0; dx < thickness; ++dx) {
        const Index px = static_cast<Index>(std::lround(x)) + dx - thickness / 2;
        const Index py = static_cast<Index>(std::lround(y)) + dy - thickness / 2;
        if (px >= 0 && py >= 0 && px < img.width() && py < img.height()) img.at(px, py) = c;
      }
    }
  }
  dash_phase += len;
}

void draw_disc(io::Image& img, double x, double y, double radius, io::Rgb c) {
  const Index x0 = std::max<Index>(0, static_cast<Index>(std::floor(x - radius)));
  const Index x1 = std::min<Index>(img.width() - 1, static_cast<Index>(std::ceil(x + radius)));
  const Index y0 = std::max<Index>(0, static_cast<Index>(std::floor(y - radius)));
  const Index y1 = std::min<Index>(img.height() - 1, static_cast<Index>(std::ceil(y + radius)));
  for (Index py = y0; py <= y1; ++py)
    for (Index px = x0; px <= x1; ++px)
      if (std::hypot(static_cast<double>(px) + 0.5 - x, static_cast<double>(py) + 0.5 - y) <=
          radius)
        img.at(px, py) = c;
}

}  // namespace erd::render
