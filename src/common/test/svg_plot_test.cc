#include "pourplan/common/svg_plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan {
namespace {

TEST(SvgPlotTest, HeatMapHasOneRectPerFiniteCellAndEscapesText) {
  HeatMap m;
  m.title = "A <area>";
  m.nx = 3;
  m.ny = 2;
  m.values = {0, 1, 2, 3, NAN, 5};
  const std::string svg = RenderHeatMapSvg(m);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("A &lt;area&gt;"), std::string::npos);
  // The cells are the rects inside the one <g> group.
  const std::size_t begin = svg.find("<g shape"), end = svg.find("</g>");
  ASSERT_NE(begin, std::string::npos);
  std::size_t cells = 0;
  for (std::size_t at = begin; (at = svg.find("<rect", at + 1)) < end;) ++cells;
  EXPECT_EQ(cells, 5u);
}

TEST(SvgPlotTest, WrongSizeIsAnInputError) {
  HeatMap m;
  m.title = "t";
  m.nx = 2;
  m.ny = 2;
  m.values = {1, 2, 3};
  EXPECT_THROW(RenderHeatMapSvg(m), InputError);
}

TEST(SvgPlotTest, LinePlotDrawsEachSeriesAndBreaksAtGaps) {
  LinePlot p;
  p.title = "v_out & g";
  p.series.push_back({"line", {0, 1, 2, 3}, {0, 1, NAN, 3}, false});
  p.series.push_back({"dots", {0, 1}, {2, 2}, true});
  const std::string svg = RenderLinePlotSvg(p);
  EXPECT_NE(svg.find("v_out &amp; g"), std::string::npos);
  // The line restarts after the gap: two move-to commands in its path.
  const std::size_t path = svg.find("<path d=\"");
  ASSERT_NE(path, std::string::npos);
  const std::string d = svg.substr(path, svg.find('"', path + 9) - path);
  EXPECT_EQ(std::count(d.begin(), d.end(), 'M'), 2);
  std::size_t dots = 0;
  for (std::size_t at = 0; (at = svg.find("<circle", at + 1)) != std::string::npos;) ++dots;
  EXPECT_EQ(dots, 2u);
  LinePlot bad;
  bad.series.push_back({"x", {0, 1}, {1}, false});
  EXPECT_THROW(RenderLinePlotSvg(bad), InputError);
  LinePlot empty;
  empty.series.push_back({"x", {NAN}, {1}, false});
  EXPECT_THROW(RenderLinePlotSvg(empty), InputError);
}

}  // namespace
}  // namespace pourplan
