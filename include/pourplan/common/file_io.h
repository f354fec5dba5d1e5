#pragma once
/// \file
/// File output that never leaves a partial file behind and reading with clear errors.

#include <filesystem>
#include <string>
#include <string_view>

namespace pourplan {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader sees either the old file or the whole new one, never a part.
/// Throws InputError when the folder does not exist or cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Reads a whole file. Throws InputError ("FILE: cannot read: REASON") when it cannot.
std::string ReadFile(const std::filesystem::path& path);

/// Creates `dir` (and parents) if missing. Throws InputError when it is a file or cannot be made.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace pourplan
