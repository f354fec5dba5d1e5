#include "pourplan/scene/pose_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"

namespace pourplan::scene {
namespace {

constexpr const char* kHeader = "t,x,y,z,qw,qx,qy,qz";
constexpr const char* kColumns[8] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string Trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

}  // namespace

PoseSamples LoadPoseFile(const std::filesystem::path& path) {
  const std::string text = ReadFile(path);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  PoseSamples out;
  auto fail = [&](const std::string& what) {
    throw InputError(path.string() + ":" + std::to_string(number) + ": " + what);
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> cells = SplitCsv(trimmed);
    for (std::string& c : cells) c = Trim(c);
    if (!header) {
      std::string joined;
      for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
      if (joined != kHeader) fail(std::string("header: expected '") + kHeader + "', found '" + trimmed + "'");
      header = true;
      continue;
    }
    if (out.times.size() >= static_cast<std::size_t>(kMaxPoses)) {
      fail("expected at most " + std::to_string(kMaxPoses) + " poses, found more");
    }
    if (cells.size() != 8)
      fail("expected 8 values (" + std::string(kHeader) + "), found " + std::to_string(cells.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) {
      const std::string& c = cells[static_cast<std::size_t>(i)];
      char* end = nullptr;
      errno = 0;
      v[i] = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size() || errno == ERANGE || !std::isfinite(v[i])) {
        fail(std::string(kColumns[i]) + ": expected a finite number, found '" + c + "'");
      }
    }
    if (!out.times.empty() && !(v[0] > out.times.back())) {
      fail("t: expected a time after " + FormatNumber(out.times.back()) + " s, found " + FormatNumber(v[0]));
    }
    Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 1e-3) {
      fail("qw,qx,qy,qz: expected a unit quaternion, found one of length " + FormatNumber(norm));
    }
    q.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(Eigen::Vector3d(v[1], v[2], v[3]));
    pose.rotate(q);
    out.times.push_back(v[0]);
    out.poses.push_back(pose);
  }
  if (!header)
    throw InputError(path.string() + ": expected the header '" + std::string(kHeader) +
                     "', found an empty file");
  if (out.times.size() < 2) {
    throw InputError(path.string() + ": expected at least 2 poses, found " +
                     std::to_string(out.times.size()));
  }
  return out;
}

void SavePoseFile(const std::filesystem::path& path, const PoseSamples& samples, const std::string& comment) {
  std::ostringstream o;
  if (!comment.empty()) o << "# " << comment << "\n";
  o << kHeader << "\n";
  char buf[256];
  for (std::size_t i = 0; i < samples.times.size(); ++i) {
    const Eigen::Vector3d p = samples.poses[i].translation();
    const Eigen::Quaterniond q(samples.poses[i].rotation());
    std::snprintf(buf, sizeof(buf), "%.6f,%.9g,%.9g,%.9g,%.12g,%.12g,%.12g,%.12g\n", samples.times[i], p.x(),
                  p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
    o << buf;
  }
  WriteFileAtomically(path, o.str());
}

}  // namespace pourplan::scene
