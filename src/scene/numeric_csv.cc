#include "numeric_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"

namespace pourplan::scene {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

void FailAtLine(const std::filesystem::path& path, int line, const std::string& what) {
  throw InputError(path.string() + ":" + std::to_string(line) + ": " + what);
}

std::vector<CsvRow> ReadNumericCsv(const std::filesystem::path& path, const std::vector<std::string>& columns,
                                   int max_rows, const std::string& noun) {
  std::string header_text;
  for (std::size_t i = 0; i < columns.size(); ++i) header_text += (i ? "," : "") + columns[i];
  const std::string text = ReadFile(path);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> cells = SplitCsv(trimmed);
    for (std::string& c : cells) c = Trim(c);
    if (!header) {
      std::string joined;
      for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
      if (joined != header_text)
        FailAtLine(path, number, "header: expected '" + header_text + "', found '" + trimmed + "'");
      header = true;
      continue;
    }
    if (rows.size() >= static_cast<std::size_t>(max_rows))
      FailAtLine(path, number, "expected at most " + std::to_string(max_rows) + " " + noun + ", found more");
    if (cells.size() != columns.size()) {
      FailAtLine(path, number,
                 "expected " + std::to_string(columns.size()) + " values (" + header_text + "), found " +
                     std::to_string(cells.size()));
    }
    CsvRow row;
    row.line = number;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = cells[i];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size() || errno == ERANGE || !std::isfinite(v))
        FailAtLine(path, number, columns[i] + ": expected a finite number, found '" + c + "'");
      row.values.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (!header)
    throw InputError(path.string() + ": expected the header '" + header_text + "', found an empty file");
  if (rows.size() < 2)
    throw InputError(path.string() + ": expected at least 2 " + noun + ", found " +
                     std::to_string(rows.size()));
  return rows;
}

}  // namespace pourplan::scene
