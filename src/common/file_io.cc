#include "pourplan/common/file_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pourplan/common/error.h"

namespace pourplan {
namespace fs = std::filesystem;

namespace {

// What an existing path is, in words, when it is not a regular file ("" when it is one or
// does not exist). Symbolic links are not followed.
std::string SpecialKind(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return "";
  if (fs::is_symlink(st)) return "a symbolic link";
  if (fs::is_directory(st)) return "a folder";
  if (fs::is_block_file(st) || fs::is_character_file(st)) return "a device";
  if (fs::is_fifo(st)) return "a named pipe";
  if (fs::is_socket(st)) return "a socket";
  return "a special file";
}

std::string Prefix(const std::string& what, const fs::path& path) {
  return what.empty() ? path.string() : what + " " + path.string();
}

}  // namespace

void CheckOutputFile(const fs::path& path, const std::string& what) {
  if (path.empty())
    throw InputError((what.empty() ? std::string("output") : what) + ": expected a file path, found ''");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(Prefix(what, path) + ": expected a path in an existing folder, found no folder '" +
                     dir.string() + "'");
  }
  const std::string kind = SpecialKind(path);
  if (!kind.empty()) {
    throw InputError(Prefix(what, path) + ": expected a regular file or a new path, found " + kind);
  }
}

void CheckOutputDirectory(const fs::path& dir, const std::string& what,
                          const std::vector<std::string>& files) {
  if (dir.empty())
    throw InputError((what.empty() ? std::string("output") : what) + ": expected a folder, found ''");
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(Prefix(what, dir) + ": expected a folder or a new path, found a file");
  }
  for (const std::string& f : files) {
    const std::string kind = SpecialKind(dir / f);
    if (!kind.empty())
      throw InputError(Prefix(what, dir) + ": " + f + ": expected a regular file or a new path, found " +
                       kind);
  }
}

void WriteFileAtomically(const fs::path& path, std::string_view content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path.string() + ": cannot write: folder '" + dir.string() + "' does not exist");
  }
  if (const std::string kind = SpecialKind(path); !kind.empty()) {
    throw InputError(path.string() + ": cannot write: expected a regular file or a new path, found " + kind);
  }
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(path.string() + ": write failed: " + std::strerror(errno));
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string() + ": cannot write: " + ec.message());
  }
}

std::string ReadFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw InputError(path.string() + ": file not found");
  }
  if (fs::is_directory(path, ec)) {
    throw InputError(path.string() + ": is a folder, expected a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path.string() + ": cannot read: " + std::strerror(errno));
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void EnsureDirectory(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError(dir.string() + ": exists and is not a folder");
    }
    return;
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(dir.string() + ": cannot create folder: " + ec.message());
  }
}

}  // namespace pourplan
