#include "erd/render/stick_panel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "erd/render/draw.h"
#include "erd/render/font.h"

namespace erd::render {

io::Image stick_panel(const float* planes, Index S, const Eigen::Vector2d& window_origin,
                      double window_side, const std::vector<Eigen::Vector2d>& joints,
                      const std::string& label) {
  constexpr Index kZoom = 2;
  io::Image img(S * kZoom, S * kZoom);
  for (Index y = 0; y < S * kZoom; ++y)
    for (Index x = 0; x < S * kZoom; ++x) {
      const Index i = (y / kZoom) * S + x / kZoom;
      const auto channel = [&](Index c) {
        return static_cast<std::uint8_t>(
            std::clamp(std::lround((planes[c * S * S + i] + 0.5) * 255.0), 0L, 255L));
      };
      img.at(x, y) = {channel(0), channel(1), channel(2)};
    }
  const auto at = [&](Index slot) {
    return Eigen::Vector2d((joints[static_cast<std::size_t>(slot)] - window_origin) *
                           static_cast<double>(S * kZoom) / window_side);
  };
  const auto colour = [](Index slot) -> io::Rgb {
    return slot < 2        ? io::Rgb{255, 255, 255}
           : slot % 2 == 0 ? io::Rgb{40, 110, 255}
                           : io::Rgb{255, 140, 0};
  };
  // Head-neck, the neck to the shoulders and the hips, then down each limb.
  static constexpr std::array<std::array<Index, 2>, 13> kBones = {{{0, 1},
                                                                   {1, 2},
                                                                   {1, 3},
                                                                   {2, 4},
                                                                   {3, 5},
                                                                   {4, 6},
                                                                   {5, 7},
                                                                   {1, 8},
                                                                   {1, 9},
                                                                   {8, 10},
                                                                   {9, 11},
                                                                   {10, 12},
                                                                   {11, 13}}};
  for (const auto& [a, b] : kBones) {
    const Eigen::Vector2d p = at(a), q = at(b);
    draw_line(img, p.x(), p.y(), q.x(), q.y(), colour(b), 3);
  }
  for (Index k = 0; k < static_cast<Index>(joints.size()); ++k)
    draw_disc(img, at(k).x(), at(k).y(), 4, colour(k));
  draw_text(img, 6, 6, label, {255, 255, 255}, 2);
  return img;
}

}  // namespace erd::render
