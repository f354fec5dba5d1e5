#include "pourplan/scene/tilt_file.h"

#include "numeric_csv.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"

namespace pourplan::scene {

TiltSamples LoadTiltFile(const std::filesystem::path& path) {
  TiltSamples out;
  for (const CsvRow& row : ReadNumericCsv(path, {"t", "theta_deg"}, kMaxTiltRows, "rows")) {
    const double t = row.values[0], deg = row.values[1];
    if (!out.times.empty() && !(t > out.times.back())) {
      FailAtLine(
          path, row.line,
          "t: expected a time after " + FormatNumber(out.times.back()) + " s, found " + FormatNumber(t));
    }
    if (!out.times.empty() && t - out.times.front() > 600.0) {
      FailAtLine(path, row.line,
                 "t: expected at most 600 s after the first row, found " +
                     FormatNumber(t - out.times.front()) + " s");
    }
    if (!(deg >= 0.0 && deg <= 180.0))
      FailAtLine(path, row.line, "theta_deg: expected a tilt in [0, 180] deg, found " + FormatNumber(deg));
    if (out.times.empty() && deg != 0.0) {
      FailAtLine(
          path, row.line,
          "theta_deg: expected 0 in the first row (the cup is filled upright), found " + FormatNumber(deg));
    }
    out.times.push_back(t);
    out.thetas.push_back(DegToRad(deg));
  }
  return out;
}

}  // namespace pourplan::scene
