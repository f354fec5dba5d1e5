#include "table_output.h"

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/geometry/table_plots.h"

namespace pourplan::apps {
namespace fs = std::filesystem;

std::vector<fs::path> WriteTablePlots(const geometry::ContainerTables& tables, const fs::path& dir) {
  EnsureDirectory(dir);
  std::vector<fs::path> written;
  const auto names = TablePlotNames(tables.container_name());
  const std::pair<geometry::TableField, std::string> plots[] = {{geometry::TableField::kArea, names[0]},
                                                                {geometry::TableField::kHead, names[1]}};
  for (const auto& [field, name] : plots) {
    const fs::path p = dir / name;
    WriteFileAtomically(p, RenderHeatMapSvg(geometry::TableHeatMap(tables, field)));
    written.push_back(p);
  }
  return written;
}

std::vector<std::string> TablePlotNames(const std::string& container_name) {
  return {container_name + "_area.svg", container_name + "_dh.svg"};
}

}  // namespace pourplan::apps
