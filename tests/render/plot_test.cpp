#include "erd/render/plot.h"

#include <gtest/gtest.h>

#include "erd/render/font.h"

#include "tests/test_util.h"

namespace erd::render {
namespace {

LinePlot two_lines() {
  LinePlot p{"walking <test>", "ms", "rad", {}, false};
  p.series.push_back({"flat & low", {0, 100, 200}, {1, 1, 1}, false});
  p.series.push_back({"published", {0, 200}, {2, 2}, true});
  return p;
}

TEST(Font, MeasuresAndDrawsGlyphs) {
  EXPECT_EQ(text_width("", 1), 0);
  EXPECT_EQ(text_width("ab", 1), 11);  // 2 cells of 6 minus the trailing spacing column
  EXPECT_EQ(text_width("ab", 3), 33);
  io::Image img(20, 10);
  draw_text(img, 0, 0, "I", {0, 0, 0});
  // 'I' is .###. over ..#.. : its stem is column 2 on every middle row.
  for (Index row = 1; row < 6; ++row) EXPECT_EQ(img.at(2, row), (io::Rgb{0, 0, 0})) << row;
  EXPECT_EQ(img.at(0, 3), (io::Rgb{255, 255, 255}));
  draw_text(img, 15, 5, "WWW", {0, 0, 0}, 2);  // clipped at the border, no crash
}

TEST(Plot, SvgHasOnePolylinePerSeriesAndEscapesText) {
  const std::string svg = plot_svg(two_lines());
  std::size_t polylines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1))
    ++polylines;
  EXPECT_EQ(polylines, 2u);
  EXPECT_NE(svg.find("walking &lt;test&gt;"), std::string::npos);
  EXPECT_NE(svg.find("flat &amp; low"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>\n"), svg.size() - 7);
}

TEST(Plot, ImageDrawsEachSeriesInItsColourWhereItsValuesAre) {
  const io::Image img = plot_image(two_lines(), 600, 400);
  ASSERT_EQ(img.width(), 600);
  // The flat series (y = 1, the first palette colour) crosses the middle column at the
  // height of y = 1 on an axis from 0 to 2: half-way between the plot's top and bottom.
  const io::Rgb blue{31, 119, 180};
  bool found = false;
  for (Index y = 0; y < img.height(); ++y) found |= img.at(300, y) == blue;
  EXPECT_TRUE(found);
}

// legend_right: the legend's sample lines lie right of the axes' frame, where no curve is.
TEST(Plot, ALegendOnTheRightLeavesTheAxesToTheCurves) {
  LinePlot p = two_lines();
  p.legend_right = true;
  const io::Image img = plot_image(p, 600, 400);
  const io::Rgb blue{31, 119, 180};
  // The frame's right edge: the rightmost column black over 150 rows (taller than any glyph).
  Index frame = -1;
  for (Index x = img.width() - 1; x >= 0 && frame < 0; --x) {
    bool line = true;
    for (Index y = 100; y < 250; ++y) {
      const io::Rgb c = img.at(x, y);
      line = line && c.r < 200 && c.g < 200 && c.b < 200;  // the 1 px frame, antialiased
    }
    if (line) frame = x;
  }
  ASSERT_GT(frame, 0);
  bool legend_outside = false;
  for (Index x = frame + 1; x < img.width(); ++x)
    for (Index y = 0; y < img.height(); ++y) legend_outside |= img.at(x, y) == blue;
  EXPECT_TRUE(legend_outside) << "the first series' legend line, right of x = " << frame;
  const std::string svg = plot_svg(p, 600, 400);
  EXPECT_NE(svg.find("flat &amp; low"), std::string::npos);
}

TEST(Plot, RejectsWhatCannotBeDrawn) {
  LinePlot bad{"t", "x", "y", {{"s", {1, 2}, {1}, false}}, false};
  EXPECT_TRUE(testing::throws_error([&] { plot_svg(bad); }, ErrorKind::kInvalidArgument,
                                    "has 2 x and 1 y values"));
  LinePlot empty{"nothing", "x", "y", {{"s", {1}, {std::nan("")}, false}}, false};
  EXPECT_TRUE(testing::throws_error([&] { plot_image(empty); }, ErrorKind::kInvalidArgument,
                                    "no finite point"));
  LinePlot log{"l", "x", "y", {{"s", {1, 2}, {10, 0}, false}}, true};
  EXPECT_TRUE(
      testing::throws_error([&] { plot_svg(log); }, ErrorKind::kInvalidArgument, "on a log axis"));
}

}  // namespace
}  // namespace erd::render
