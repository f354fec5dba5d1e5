#pragma once
/// \file
/// Simulator outputs a person can open: particles as legacy VTK polydata (ParaView), and the
/// per-step report as CSV.

#include <filesystem>
#include <ostream>
#include <string>

#include "pourplan/fluid/simulator.h"

namespace pourplan::fluid {

/// Writes the live particles with their velocity (atomically) as VTK legacy polydata.
void WriteParticlesVtk(const Simulator& sim, const std::filesystem::path& path);

/// The CSV header and one row of a step report (columns documented in docs/fluid.md).
std::string StepCsvHeader();
std::string StepCsvRow(const StepReport& r, double particle_volume);

}  // namespace pourplan::fluid
