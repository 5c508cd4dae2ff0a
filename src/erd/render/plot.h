// File: render/plot.h
//
// Line plots for people: error-versus-horizon curves of `erd eval` results (published
// numbers as dashed reference curves) and training curves from `erd train` logs. One layout
// (axes with 1-2-5 ticks, a legend, a title), two outputs: SVG text for papers and web pages,
// and an Image (PNG) drawn with the built-in bitmap font.
//
//   render::LinePlot p{"walking", "ms after the last observed frame", "Euler error (rad)"};
//   p.series.push_back({"zero-velocity", {80, 160}, {0.39, 0.68}});
//   io::write_png("curves.png", render::plot_image(p));
#pragma once

#include <string>
#include <vector>

#include "erd/io/image.h"

namespace erd::render {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // same length; non-finite points break the line
  bool dashed = false;       // reference curves (published numbers)
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  bool log_y = false;         // training losses span decades
  bool legend_below = false;  // the legend at the lower right (curves that rise, as PCK's)
  // The legend right of the axes, outside them (many curves that fill the plot, as speed over
  // a long synthesis); the axes narrow to make room.
  bool legend_right = false;
};

// Both throw kInvalidArgument for a plot with no finite point, mismatched x/y lengths, or a
// non-positive value on a log axis.
std::string plot_svg(const LinePlot& plot, Index width = 800, Index height = 500);
io::Image plot_image(const LinePlot& plot, Index width = 800, Index height = 500);

}  // namespace erd::render
