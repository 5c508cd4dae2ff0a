#include "erd/render/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "erd/core/error.h"
#include "erd/io/table.h"
#include "erd/render/draw.h"
#include "erd/render/font.h"

namespace erd::render {
namespace {

// Tableau 10: distinguishable, and readable by most colour-blind viewers.
constexpr io::Rgb kPalette[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                                {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                {188, 189, 34},  {23, 190, 207}};
constexpr Index kPaletteSize = sizeof kPalette / sizeof kPalette[0];

// Where everything goes: the data ranges, the ticks and the pixel frame of the plot area.
struct Layout {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // y in log10 units on a log axis
  std::vector<double> x_ticks, y_ticks;
  Index left = 0, right = 0, top = 0, bottom = 0;  // plot area in pixels
  bool log_y = false;

  double px(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }
  double py(double y) const {
    const double v = log_y ? std::log10(y) : y;
    return bottom - (v - y_min) / (y_max - y_min) * (bottom - top);
  }
};

// Ticks at 1, 2 or 5 times a power of ten, about `target` of them, covering [lo, hi].
std::vector<double> nice_ticks(double& lo, double& hi, int target) {
  if (hi <= lo) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (double t = lo; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

std::string tick_label(double v, bool log_axis) {
  if (log_axis) v = std::pow(10.0, v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Index legend_chars(const LinePlot& plot) {
  std::size_t n = 0;
  for (const PlotSeries& s : plot.series) n = std::max(n, s.name.size());
  return static_cast<Index>(n);
}

// The legend's width in the PNG (its 2x font, the sample line and the gaps); the SVG's 13 px
// text is narrower, so the same room fits both.
Index legend_width(const LinePlot& plot) { return 60 + legend_chars(plot) * kCellWidth * 2; }

Layout layout(const LinePlot& plot, Index width, Index height) {
  Layout l;
  l.log_y = plot.log_y;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const PlotSeries& s : plot.series) {
    ERD_CHECK(s.x.size() == s.y.size(), ErrorKind::kInvalidArgument, "plot: series \"", s.name,
              "\" has ", s.x.size(), " x and ", s.y.size(), " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      ERD_CHECK(!plot.log_y || s.y[i] > 0, ErrorKind::kInvalidArgument, "plot: series \"", s.name,
                "\" has the value ", s.y[i], " on a log axis");
      const double y = plot.log_y ? std::log10(s.y[i]) : s.y[i];
      x_lo = std::min(x_lo, s.x[i]);
      x_hi = std::max(x_hi, s.x[i]);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
  }
  ERD_CHECK(std::isfinite(x_lo), ErrorKind::kInvalidArgument, "plot \"", plot.title,
            "\": no finite point to draw");
  if (!plot.log_y) y_lo = std::min(y_lo, 0.0);  // errors and losses read best from zero
  l.x_min = x_lo;
  l.x_max = x_hi;
  l.y_min = y_lo;
  l.y_max = y_hi;
  l.x_ticks = nice_ticks(l.x_min, l.x_max, 8);
  if (plot.log_y) {
    l.y_min = std::floor(l.y_min);
    l.y_max = std::max(std::ceil(l.y_max), l.y_min + 1);
    for (double t = l.y_min; t <= l.y_max + 1e-9; t += 1) l.y_ticks.push_back(t);
  } else {
    l.y_ticks = nice_ticks(l.y_min, l.y_max, 6);
  }
  Index label_width = 0;
  for (double t : l.y_ticks)
    label_width = std::max(label_width, text_width(tick_label(t, l.log_y)));
  l.left = 2 * label_width + 24;
  l.right = width - 40 - (plot.legend_right ? legend_width(plot) : 0);
  l.top = 64;
  l.bottom = height - 60;
  return l;
}

std::string svg_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string hex(io::Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

}  // namespace

std::string plot_svg(const LinePlot& plot, Index width, Index height) {
  const Layout l = layout(plot, width, height);
  std::string out;
  auto num = [](double v) { return io::format_fixed(v, 1); };
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
         "\" height=\"" + std::to_string(height) +
         "\" font-family=\"sans-serif\" font-size=\"13\">\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text x=\"" + std::to_string(width / 2) +
         "\" y=\"28\" text-anchor=\"middle\" font-size=\"17\">" + svg_escape(plot.title) +
         "</text>\n";
  for (double t : l.x_ticks) {
    const std::string x = num(l.px(t));
    out += "<line x1=\"" + x + "\" y1=\"" + std::to_string(l.top) + "\" x2=\"" + x + "\" y2=\"" +
           std::to_string(l.bottom) + "\" stroke=\"#e6e6e6\"/>\n";
    out += "<text x=\"" + x + "\" y=\"" + std::to_string(l.bottom + 18) +
           "\" text-anchor=\"middle\">" + tick_label(t, false) + "</text>\n";
  }
  for (double t : l.y_ticks) {
    const double v = l.log_y ? std::pow(10.0, t) : t;
    const std::string y = num(l.py(v));
    out += "<line x1=\"" + std::to_string(l.left) + "\" y1=\"" + y + "\" x2=\"" +
           std::to_string(l.right) + "\" y2=\"" + y + "\" stroke=\"#e6e6e6\"/>\n";
    out += "<text x=\"" + std::to_string(l.left - 6) + "\" y=\"" + num(l.py(v) + 4) +
           "\" text-anchor=\"end\">" + tick_label(t, l.log_y) + "</text>\n";
  }
  out += "<rect x=\"" + std::to_string(l.left) + "\" y=\"" + std::to_string(l.top) + "\" width=\"" +
         std::to_string(l.right - l.left) + "\" height=\"" + std::to_string(l.bottom - l.top) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  out += "<text x=\"" + std::to_string((l.left + l.right) / 2) + "\" y=\"" +
         std::to_string(height - 18) + "\" text-anchor=\"middle\">" + svg_escape(plot.x_label) +
         "</text>\n";
  out += "<text transform=\"translate(16," + std::to_string((l.top + l.bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + svg_escape(plot.y_label) + "</text>\n";
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const std::string color = hex(kPalette[static_cast<Index>(k) % kPaletteSize]);
    std::string points;
    auto flush = [&] {
      if (points.empty()) return;
      out += "<polyline fill=\"none\" stroke=\"" + color + "\" stroke-width=\"2\"" +
             (s.dashed ? " stroke-dasharray=\"8,6\"" : "") + " points=\"" + points + "\"/>\n";
      points.clear();
    };
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += (points.empty() ? "" : " ") + num(l.px(s.x[i])) + "," + num(l.py(s.y[i]));
    }
    flush();
    const auto n = static_cast<Index>(plot.series.size()), row = static_cast<Index>(k);
    const Index ly = plot.legend_below ? l.bottom - 10 - (n - 1 - row) * 18 : l.top + 18 + row * 18;
    const Index lx =
        plot.legend_right ? l.right + 20 : l.right - 50 - 8 * legend_chars(plot);  // ~8 px a char
    out += "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(ly - 4) + "\" x2=\"" +
           std::to_string(lx + 30) + "\" y2=\"" + std::to_string(ly - 4) + "\" stroke=\"" + color +
           "\" stroke-width=\"2\"" + (s.dashed ? " stroke-dasharray=\"8,6\"" : "") + "/>\n";
    out += "<text x=\"" + std::to_string(lx + 36) + "\" y=\"" + std::to_string(ly) + "\">" +
           svg_escape(s.name) + "</text>\n";
  }
  out += "</svg>\n";
  return out;
}

io::Image plot_image(const LinePlot& plot, Index width, Index height) {
  const Layout l = layout(plot, width, height);
  io::Image img(width, height);
  const io::Rgb black{0, 0, 0}, grid{230, 230, 230};
  double phase = 0.0;
  for (double t : l.x_ticks) {
    const double x = l.px(t);
    draw_line(img, x, l.top, x, l.bottom, grid, 1, false, phase);
    const std::string s = tick_label(t, false);
    draw_text(img, static_cast<Index>(x) - text_width(s, 2) / 2, l.bottom + 8, s, black, 2);
  }
  for (double t : l.y_ticks) {
    const double y = l.py(l.log_y ? std::pow(10.0, t) : t);
    draw_line(img, l.left, y, l.right, y, grid, 1, false, phase);
    const std::string s = tick_label(t, l.log_y);
    draw_text(img, l.left - 8 - text_width(s, 2), static_cast<Index>(y) - text_height(2) / 2, s,
              black, 2);
  }
  for (auto [x0, y0, x1, y1] : {std::array<Index, 4>{l.left, l.top, l.right, l.top},
                                std::array<Index, 4>{l.left, l.bottom, l.right, l.bottom},
                                std::array<Index, 4>{l.left, l.top, l.left, l.bottom},
                                std::array<Index, 4>{l.right, l.top, l.right, l.bottom}}) {
    draw_line(img, x0, y0, x1, y1, black, 1, false, phase);
  }
  draw_text(img, width / 2 - text_width(plot.title, 2) / 2, 16, plot.title, black, 2);
  draw_text(img, (l.left + l.right) / 2 - text_width(plot.x_label, 2) / 2, height - 30,
            plot.x_label, black, 2);
  draw_text(img, 8, l.top - 26, plot.y_label, black, 2);
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const io::Rgb c = kPalette[static_cast<Index>(k) % kPaletteSize];
    phase = 0.0;
    for (std::size_t i = 1; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i - 1]) || !std::isfinite(s.y[i - 1]) || !std::isfinite(s.x[i]) ||
          !std::isfinite(s.y[i]))
        continue;
      draw_line(img, l.px(s.x[i - 1]), l.py(s.y[i - 1]), l.px(s.x[i]), l.py(s.y[i]), c, 3, s.dashed,
                phase);
    }
    const auto n = static_cast<Index>(plot.series.size()), row = static_cast<Index>(k);
    const Index ly = plot.legend_below ? l.bottom - 14 - (n - row) * 22 : l.top + 14 + row * 22;
    const Index lx = plot.legend_right ? l.right + 20 : l.right - legend_width(plot);
    phase = 0.0;
    draw_line(img, lx, ly + 7, lx + 40, ly + 7, c, 3, s.dashed, phase);
    draw_text(img, lx + 50, ly, s.name, black, 2);
  }
  return img;
}

}  // namespace erd::render
