#pragma once
/// \file
/// Plots as standalone SVG text: heat maps (the paper's Fig. AFunc) and line plots (Fig. Error,
/// Fig. Synthesis).
/// Written here because no Debian plotting library fits a C++ CLI without pulling in a GUI
/// toolkit; SVG opens in any browser and converts to PNG with rsvg-convert.

#include <string>
#include <vector>

namespace pourplan {

/// A scalar field sampled on a regular nx-by-ny grid over [x_min, x_max] x [y_min, y_max].
struct HeatMap {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::string value_label;
  double x_min = 0.0;
  double x_max = 1.0;
  double y_min = 0.0;
  double y_max = 1.0;
  int nx = 0;
  int ny = 0;
  /// Row-major samples, values[iy * nx + ix]; size nx * ny. NaN cells are left blank.
  std::vector<double> values;
};

/// Renders `map` as an SVG document with axes, ticks and a colour bar (viridis).
/// Throws InputError when values.size() != nx * ny or a range is empty.
std::string RenderHeatMapSvg(const HeatMap& map);

/// One series of a line plot: points (x[i], y[i]); non-finite points break the line.
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool markers = false;  ///< dots instead of a line (measured samples)
};
struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};
/// `text` with <, >, & and " as XML entities (for SVG and HTML text and attributes).
std::string XmlEscape(const std::string& text);

/// Renders `plot` as an SVG document with axes, ticks and a legend; the ranges cover every
/// finite point. Throws InputError when a series' x and y differ in size or no point is finite.
std::string RenderLinePlotSvg(const LinePlot& plot);

}  // namespace pourplan
