#pragma once
/// \file
/// File output that never leaves a partial file behind and reading with clear errors.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pourplan {

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
/// reader sees either the old file or the whole new one, never a part.
/// Throws InputError when the folder does not exist or cannot be written, and when `path` is
/// a folder, a symbolic link, a device or another special file (the rename would put a regular
/// file in its place: as root, `-o /dev/null` would replace /dev/null).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Checks, before any work, that `path` can be written as a regular file: its folder exists
/// and it is new or a regular file, not a folder, a symbolic link, a device or other special
/// file. Throws InputError "WHAT PATH: expected ..., found ..." (`what`: the option or field,
/// "-o"; empty: the path alone).
void CheckOutputFile(const std::filesystem::path& path, const std::string& what);

/// The same for an output folder: new (EnsureDirectory makes it and its parents) or a folder,
/// and each of `files` in it (when it exists) new or a regular file.
void CheckOutputDirectory(const std::filesystem::path& dir, const std::string& what,
                          const std::vector<std::string>& files = {});

/// Reads a whole file. Throws InputError ("FILE: cannot read: REASON") when it cannot.
std::string ReadFile(const std::filesystem::path& path);

/// Creates `dir` (and parents) if missing. Throws InputError when it is a file or cannot be made.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace pourplan
