#include "pourplan/common/svg_plot.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace pourplan
