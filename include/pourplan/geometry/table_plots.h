#pragma once
/// \file
/// Heat maps of the tables over (theta, vol), like the paper's Fig. AFunc.

#include "pourplan/common/svg_plot.h"
#include "pourplan/geometry/container_tables.h"

namespace pourplan::geometry {

enum class TableField { kArea, kHead, kLevel };

/// A heat map of `field` with theta [deg] across and vol [ml] up, sampled at most
/// `max_theta` x `max_volume` cells (every k-th table node).
HeatMap TableHeatMap(const ContainerTables& tables, TableField field, int max_theta = 91,
                     int max_volume = 101);

}  // namespace pourplan::geometry
