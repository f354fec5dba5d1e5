#include "pourplan/scene/pose_file.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "numeric_csv.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"

namespace pourplan::scene {
namespace {
constexpr const char* kHeader = "t,x,y,z,qw,qx,qy,qz";
}  // namespace

PoseSamples LoadPoseFile(const std::filesystem::path& path) {
  PoseSamples out;
  for (const CsvRow& row :
       ReadNumericCsv(path, {"t", "x", "y", "z", "qw", "qx", "qy", "qz"}, kMaxPoses, "poses")) {
    const std::vector<double>& v = row.values;
    if (!out.times.empty() && !(v[0] > out.times.back())) {
      FailAtLine(
          path, row.line,
          "t: expected a time after " + FormatNumber(out.times.back()) + " s, found " + FormatNumber(v[0]));
    }
    Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > 1e-3) {
      FailAtLine(path, row.line,
                 "qw,qx,qy,qz: expected a unit quaternion, found one of length " + FormatNumber(norm));
    }
    q.normalize();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translate(Eigen::Vector3d(v[1], v[2], v[3]));
    pose.rotate(q);
    out.times.push_back(v[0]);
    out.poses.push_back(pose);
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
