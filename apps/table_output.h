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

/// Throws InputError when `path`'s folder does not exist (checked before any work is done).
void CheckOutputFolder(const std::filesystem::path& path, const std::string& option);

}  // namespace pourplan::apps
