#pragma once
/// \file
/// The CSV tables pourplan reads (pose files, tilt files): optional "#" comment lines, a
/// header naming the columns, then rows of finite numbers. Private to the scene module.

#include <filesystem>
#include <string>
#include <vector>

namespace pourplan::scene {

struct CsvRow {
  int line = 0;                ///< 1-based line in the file
  std::vector<double> values;  ///< one per column
};

/// Reads `path`: the header must be exactly `columns` joined by commas, every row as many
/// finite numbers, at most `max_rows` (`noun` names a row in errors: "poses", "rows"), at
/// least two. Throws InputError "FILE:LINE: COLUMN: expected ..., found ...".
std::vector<CsvRow> ReadNumericCsv(const std::filesystem::path& path, const std::vector<std::string>& columns,
                                   int max_rows, const std::string& noun);

/// Throws InputError "FILE:LINE: WHAT".
[[noreturn]] void FailAtLine(const std::filesystem::path& path, int line, const std::string& what);

}  // namespace pourplan::scene
