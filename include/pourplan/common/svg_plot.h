#pragma once
/// \file
/// Plots as standalone SVG text: heat maps (the paper's Fig. AFunc) and, later, line plots.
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

}  // namespace pourplan
