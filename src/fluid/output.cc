#include "pourplan/fluid/output.h"

#include <cstdio>
#include <sstream>

#include "pourplan/common/file_io.h"

namespace pourplan::fluid {

void WriteParticlesVtk(const Simulator& sim, const std::filesystem::path& path) {
  const auto& x = sim.positions();
  const auto& v = sim.velocities();
  std::ostringstream out;
  std::vector<std::size_t> keep;
  const Eigen::AlignedBox3d box = sim.domain();
  for (std::size_t p = 0; p < x.size(); ++p) {
    if (!box.contains(x[p])) continue;
    keep.push_back(p);
  }
  out << "# vtk DataFile Version 3.0\npourplan particles t=" << sim.time() << " s\nASCII\nDATASET POLYDATA\n";
  out << "POINTS " << keep.size() << " float\n";
  char buf[96];
  for (std::size_t p : keep) {
    std::snprintf(buf, sizeof(buf), "%.6g %.6g %.6g\n", x[p].x(), x[p].y(), x[p].z());
    out << buf;
  }
  out << "VERTICES " << keep.size() << " " << 2 * keep.size() << "\n";
  for (std::size_t i = 0; i < keep.size(); ++i) out << "1 " << i << "\n";
  out << "POINT_DATA " << keep.size() << "\nVECTORS velocity float\n";
  for (std::size_t p : keep) {
    std::snprintf(buf, sizeof(buf), "%.5g %.5g %.5g\n", v[p].x(), v[p].y(), v[p].z());
    out << buf;
  }
  WriteFileAtomically(path, out.str());
}

std::string StepCsvHeader() {
  return "time_s,dt_s,volume_in_source_m3,v_out_m_s,left_source,in_source,in_target,in_flight,spilled,in_"
         "solid,"
         "max_speed_m_s,pressure_iterations,pressure_residual,liquid_cells,volume_drift\n";
}

std::string StepCsvRow(const StepReport& r, double) {
  char buf[320];
  std::snprintf(buf, sizeof(buf), "%.6f,%.6g,%.6g,%.5g,%d,%d,%d,%d,%d,%d,%.5g,%d,%.3g,%d,%.5f\n", r.time, r.dt,
                r.volume_in_source, r.v_out, r.left_source, r.counts.in_source, r.counts.in_target,
                r.counts.in_flight, r.counts.spilled, r.counts.in_solid, r.max_speed, r.pressure_iterations,
                r.pressure_residual, r.liquid_cells, 1.0 / r.density_ratio - 1.0);
  return buf;
}

}  // namespace pourplan::fluid
