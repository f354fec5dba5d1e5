#pragma once
// Shared by `tables` and `demo`: building, writing and plotting a container's tables.

#include <filesystem>
#include <string>
#include <vector>

#include "pourplan/geometry/container.h"
#include "pourplan/geometry/container_tables.h"

namespace pourplan::apps {

/// Writes NAME_area.svg and NAME_dh.svg into `dir` (created if missing); returns their paths.
std::vector<std::filesystem::path> WriteTablePlots(const geometry::ContainerTables& tables,
                                                   const std::filesystem::path& dir);

/// The names WriteTablePlots gives the plots of `container_name` (checked before any work).
std::vector<std::string> TablePlotNames(const std::string& container_name);

}  // namespace pourplan::apps
