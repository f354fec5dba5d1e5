#pragma once
/// \file
/// One training pour in the full simulator, recorded step by step as identification samples.

#include <functional>
#include <string>
#include <vector>

#include "pourplan/fluid/simulator.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/identify/pours.h"
#include "pourplan/model/identification.h"

namespace pourplan::identify {

using model::Liquid;

struct PourResult {
  PourSpec spec;
  std::vector<model::PourSample> samples;
  double seeded_volume = 0.0;  ///< [m^3]
  int particles = 0;
  int steps = 0;  ///< simulator steps (more than samples)
  double wall_seconds = 0.0;
  bool interrupted = false;
  std::string failure;  ///< the simulator's, when the pour blew up (the samples stop there)
  fluid::ParticleCounts final_counts;
};

/// The head over the lip from the liquid itself: the highest particles in the tilt plane
/// (within 1.5 dx of it), binned by dx along world x over the 8 cells inside the lip, fitted
/// by a least-squares cubic and evaluated at the lip; minus the lip's height. NaN when fewer
/// than 4 bins hold liquid. `in_b` flags the particles inside B.
double DynamicHead(const std::vector<Eigen::Vector3d>& positions, const std::vector<char>& in_b,
                   const Eigen::Isometry3d& pose, const geometry::Container& container, double dx);

/// Runs `spec` at cell size `dx`, recording one sample per frame of `sample_seconds` (the
/// simulator steps land on the frame ends; v_out is the mean speed of every particle that
/// left B during the frame). `cancelled` is polled every step (a true answer ends the pour
/// early with `interrupted` set); `progress` gets the simulated fraction done.
inline constexpr double kDefaultSampleSeconds = 1.0 / 60.0;
PourResult SimulatePour(const geometry::Container& container, const geometry::ContainerTables& tables,
                        const Liquid& liquid, const PourSpec& spec, double dx,
                        double sample_seconds = kDefaultSampleSeconds,
                        const std::function<bool()>& cancelled = {},
                        const std::function<void(double)>& progress = {});

}  // namespace pourplan::identify
