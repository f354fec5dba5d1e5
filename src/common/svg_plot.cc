#include "pourplan/common/svg_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pourplan/common/error.h"

namespace pourplan {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}
namespace {

// Viridis at 9 evenly spaced stops (matplotlib's published values, rounded).
constexpr std::array<std::array<double, 3>, 9> kViridis = {{{0.267, 0.005, 0.329},
                                                            {0.283, 0.141, 0.458},
                                                            {0.254, 0.265, 0.530},
                                                            {0.207, 0.372, 0.553},
                                                            {0.164, 0.471, 0.558},
                                                            {0.128, 0.567, 0.551},
                                                            {0.135, 0.659, 0.518},
                                                            {0.267, 0.749, 0.441},
                                                            {0.993, 0.906, 0.144}}};

std::string Colour(double t) {
  t = std::clamp(t, 0.0, 1.0) * (kViridis.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  char buf[8];
  int rgb[3];
  for (int c = 0; c < 3; ++c) {
    rgb[c] = static_cast<int>(std::lround(255.0 * ((1 - f) * kViridis[i][c] + f * kViridis[i + 1][c])));
  }
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}


std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

std::string Fixed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

// Up to ~6 "nice" tick values covering [lo, hi].
std::vector<double> Ticks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) {
    ticks.push_back(std::abs(t) < 1e-9 * span ? 0.0 : t);  // no "-0" labels
  }
  return ticks;
}

}  // namespace

std::string RenderHeatMapSvg(const HeatMap& map) {
  if (map.nx <= 0 || map.ny <= 0 ||
      map.values.size() != static_cast<std::size_t>(map.nx) * static_cast<std::size_t>(map.ny)) {
    throw InputError("heat map '" + map.title + "': expected " + std::to_string(map.nx) + "x" +
                     std::to_string(map.ny) + " values, found " + std::to_string(map.values.size()));
  }
  if (!(map.x_max > map.x_min) || !(map.y_max > map.y_min)) {
    throw InputError("heat map '" + map.title + "': empty axis range");
  }
  double vmin = std::numeric_limits<double>::infinity();
  double vmax = -vmin;
  for (double v : map.values) {
    if (std::isfinite(v)) {
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  }
  if (!std::isfinite(vmin)) vmin = vmax = 0.0;
  const double vspan = vmax > vmin ? vmax - vmin : 1.0;

  const double left = 80, top = 40, width = 480, height = 360, bar_x = left + width + 30;
  const double total_w = bar_x + 110, total_h = top + height + 60;
  const double cw = width / map.nx, ch = height / map.ny;
  std::string s;
  s.reserve(64 * map.values.size() + 4096);
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Fixed(total_w) + "\" height=\"" +
       Fixed(total_h) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + Fixed(left + width / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" +
       XmlEscape(map.title) + "</text>\n<g shape-rendering=\"crispEdges\">\n";
  for (int iy = 0; iy < map.ny; ++iy) {
    for (int ix = 0; ix < map.nx; ++ix) {
      const double v = map.values[static_cast<std::size_t>(iy) * map.nx + ix];
      if (!std::isfinite(v)) continue;
      // Cells are drawn slightly oversized so that no hairline gaps appear between them.
      s += "<rect x=\"" + Fixed(left + ix * cw) + "\" y=\"" + Fixed(top + height - (iy + 1) * ch) +
           "\" width=\"" + Num(cw + 0.6) + "\" height=\"" + Num(ch + 0.6) + "\" fill=\"" +
           Colour((v - vmin) / vspan) + "\"/>\n";
    }
  }
  s += "</g>\n<rect x=\"" + Fixed(left) + "\" y=\"" + Fixed(top) + "\" width=\"" + Fixed(width) +
       "\" height=\"" + Fixed(height) + "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : Ticks(map.x_min, map.x_max)) {
    const double x = left + (t - map.x_min) / (map.x_max - map.x_min) * width;
    s += "<line x1=\"" + Fixed(x) + "\" y1=\"" + Fixed(top + height) + "\" x2=\"" + Fixed(x) + "\" y2=\"" +
         Fixed(top + height + 5) + "\" stroke=\"black\"/><text x=\"" + Fixed(x) + "\" y=\"" +
         Fixed(top + height + 18) + "\" text-anchor=\"middle\">" + Num(t) + "</text>\n";
  }
  for (double t : Ticks(map.y_min, map.y_max)) {
    const double y = top + height - (t - map.y_min) / (map.y_max - map.y_min) * height;
    s += "<line x1=\"" + Fixed(left - 5) + "\" y1=\"" + Fixed(y) + "\" x2=\"" + Fixed(left) + "\" y2=\"" +
         Fixed(y) + "\" stroke=\"black\"/><text x=\"" + Fixed(left - 8) + "\" y=\"" + Fixed(y + 4) +
         "\" text-anchor=\"end\">" + Num(t) + "</text>\n";
  }
  s += "<text x=\"" + Fixed(left + width / 2) + "\" y=\"" + Fixed(top + height + 40) +
       "\" text-anchor=\"middle\">" + XmlEscape(map.x_label) + "</text>\n";
  s += "<text transform=\"translate(20," + Fixed(top + height / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + XmlEscape(map.y_label) + "</text>\n";
  // Colour bar.
  const int bar_steps = 64;
  for (int i = 0; i < bar_steps; ++i) {
    s += "<rect x=\"" + Fixed(bar_x) + "\" y=\"" + Fixed(top + height - (i + 1) * height / bar_steps) +
         "\" width=\"18\" height=\"" + Num(height / bar_steps + 0.6) + "\" fill=\"" +
         Colour((i + 0.5) / bar_steps) + "\"/>\n";
  }
  s += "<rect x=\"" + Fixed(bar_x) + "\" y=\"" + Fixed(top) + "\" width=\"18\" height=\"" + Fixed(height) +
       "\" fill=\"none\" stroke=\"black\"/>\n";
  if (vmax > vmin) {
    for (double t : Ticks(vmin, vmax)) {
      const double y = top + height - (t - vmin) / vspan * height;
      s += "<text x=\"" + Fixed(bar_x + 24) + "\" y=\"" + Fixed(y + 4) + "\">" + Num(t) + "</text>\n";
    }
  }
  s += "<text transform=\"translate(" + Fixed(bar_x + 95) + "," + Fixed(top + height / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + XmlEscape(map.value_label) + "</text>\n";
  s += "</svg>\n";
  return s;
}

std::string RenderLinePlotSvg(const LinePlot& plot) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : plot.series) {
    if (s.x.size() != s.y.size())
      throw InputError("line plot: series '" + s.label + "': x and y differ in size");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (!(x1 >= x0)) throw InputError("line plot '" + plot.title + "': no finite point to draw");
  if (x1 == x0) x1 = x0 + 1;
  if (y1 == y0) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  constexpr double kW = 720, kH = 420, kLeft = 80, kRight = 180, kTop = 40, kBottom = 60;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto px = [&](double x) { return kLeft + pw * (x - x0) / (x1 - x0); };
  auto py = [&](double y) { return kTop + ph * (1 - (y - y0) / (y1 - y0)); };
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(kW) + "\" height=\"" +
                    Num(kH) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
                    "fill=\"white\"/>\n";
  svg += "<text x=\"" + Num(kLeft + pw / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" +
         XmlEscape(plot.title) + "</text>\n";
  svg += "<rect x=\"" + Num(kLeft) + "\" y=\"" + Num(kTop) + "\" width=\"" + Num(pw) + "\" height=\"" +
         Num(ph) + "\" fill=\"none\" stroke=\"black\"/>\n";
  for (double t : Ticks(x0, x1)) {
    svg += "<line x1=\"" + Fixed(px(t)) + "\" x2=\"" + Fixed(px(t)) + "\" y1=\"" + Num(kTop + ph) +
           "\" y2=\"" + Num(kTop + ph + 5) + "\" stroke=\"black\"/><text x=\"" + Fixed(px(t)) + "\" y=\"" +
           Num(kTop + ph + 18) + "\" text-anchor=\"middle\">" + Num(t) + "</text>\n";
  }
  for (double t : Ticks(y0, y1)) {
    svg += "<line x1=\"" + Num(kLeft - 5) + "\" x2=\"" + Num(kLeft + pw) + "\" y1=\"" + Fixed(py(t)) +
           "\" y2=\"" + Fixed(py(t)) + "\" stroke=\"#dddddd\"/><text x=\"" + Num(kLeft - 8) + "\" y=\"" +
           Fixed(py(t) + 4) + "\" text-anchor=\"end\">" + Num(t) + "</text>\n";
  }
  svg += "<text x=\"" + Num(kLeft + pw / 2) + "\" y=\"" + Num(kH - 15) + "\" text-anchor=\"middle\">" +
         XmlEscape(plot.x_label) + "</text>\n";
  svg += "<text transform=\"translate(20," + Num(kTop + ph / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
         XmlEscape(plot.y_label) + "</text>\n";
  for (std::size_t k = 0; k < plot.series.size(); ++k) {
    const PlotSeries& s = plot.series[k];
    const std::string colour = kColours[k % 6];
    if (s.markers) {
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
        svg += "<circle cx=\"" + Fixed(px(s.x[i])) + "\" cy=\"" + Fixed(py(s.y[i])) + "\" r=\"1.8\" fill=\"" +
               colour + "\"/>";
      }
      svg += "\n";
    } else {
      std::string path;
      bool pen = false;
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        path += (pen ? " L" : " M") + Fixed(px(s.x[i])) + " " + Fixed(py(s.y[i]));
        pen = true;
      }
      svg += "<path d=\"" + path + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.6\"/>\n";
    }
    const double ly = kTop + 14 + 20 * static_cast<double>(k);
    svg += "<rect x=\"" + Num(kLeft + pw + 12) + "\" y=\"" + Num(ly - 8) +
           "\" width=\"14\" height=\"8\" fill=\"" + colour + "\"/><text x=\"" + Num(kLeft + pw + 32) +
           "\" y=\"" + Num(ly) + "\">" + XmlEscape(s.label) + "</text>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace pourplan
