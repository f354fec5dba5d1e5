#include "table_output.h"

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/geometry/table_plots.h"

namespace pourplan::apps {
namespace fs = std::filesystem;

std::vector<fs::path> WriteTablePlots(const geometry::ContainerTables& tables, const fs::path& dir) {
  EnsureDirectory(dir);
  std::vector<fs::path> written;
  const std::string stem = tables.container_name();
  const std::pair<geometry::TableField, const char*> plots[] = {{geometry::TableField::kArea, "_area.svg"},
                                                                {geometry::TableField::kHead, "_dh.svg"}};
  for (const auto& [field, suffix] : plots) {
    const fs::path p = dir / (stem + suffix);
    WriteFileAtomically(p, RenderHeatMapSvg(geometry::TableHeatMap(tables, field)));
    written.push_back(p);
  }
  return written;
}

void CheckOutputFolder(const fs::path& path, const std::string& option) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(option + " " + path.string() +
                     ": expected a path in an existing folder, found no folder '" + dir.string() + "'");
  }
  if (fs::is_directory(path, ec)) {
    throw InputError(option + " " + path.string() + ": expected a file path, found a folder");
  }
}

}  // namespace pourplan::apps
