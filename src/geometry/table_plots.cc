#include "pourplan/geometry/table_plots.h"

#include <algorithm>

namespace pourplan::geometry {

HeatMap TableHeatMap(const ContainerTables& t, TableField field, int max_theta, int max_volume) {
  const int step_t = std::max(1, (t.theta_samples() - 1 + max_theta - 2) / (max_theta - 1));
  const int step_v = std::max(1, (t.volume_samples() - 1 + max_volume - 2) / (max_volume - 1));
  HeatMap m;
  m.nx = (t.theta_samples() - 1) / step_t + 1;
  m.ny = (t.volume_samples() - 1) / step_v + 1;
  const double dt_deg = 180.0 / (t.theta_samples() - 1) * step_t;
  const double dv_ml = t.volume_step() * 1e6 * step_v;
  // Each cell is centred on its table node.
  m.x_min = -0.5 * dt_deg;
  m.x_max = (m.nx - 0.5) * dt_deg;
  m.y_min = -0.5 * dv_ml;
  m.y_max = (m.ny - 0.5) * dv_ml;
  m.x_label = "tilt theta [deg]";
  m.y_label = "volume in the container [ml]";
  switch (field) {
    case TableField::kArea:
      m.title = t.container_name() + ": outflow area A(theta, vol)";
      m.value_label = "A [cm^2]";
      break;
    case TableField::kHead:
      m.title = t.container_name() + ": head over the lip dh(theta, vol)";
      m.value_label = "dh [mm]";
      break;
    case TableField::kLevel:
      m.title = t.container_name() + ": free-surface level h_w(theta, vol)";
      m.value_label = "h_w [mm]";
      break;
  }
  m.values.resize(static_cast<std::size_t>(m.nx) * m.ny);
  for (int iy = 0; iy < m.ny; ++iy) {
    for (int ix = 0; ix < m.nx; ++ix) {
      const int i = ix * step_t, j = iy * step_v;
      double v = 0.0;
      switch (field) {
        case TableField::kArea: v = t.AreaAt(i, j) * 1e4; break;
        case TableField::kHead: v = t.DhAt(i, j) * 1e3; break;
        case TableField::kLevel: v = t.LevelAt(i, j) * 1e3; break;
      }
      m.values[static_cast<std::size_t>(iy) * m.nx + ix] = v;
    }
  }
  return m;
}

}  // namespace pourplan::geometry
