#pragma once
/// \file
/// The paper's outflow speed v_out: the mean speed of the particles that were inside the
/// source's bounding volume B at the end of the last step and are outside it now.

#include <Eigen/Core>
#include <vector>

namespace pourplan::fluid {

struct OutflowMeasure {
  int left = 0;             ///< particles that left B in this step
  double mean_speed = 0.0;  ///< their mean speed [m/s]; 0 when none left
};

/// `was_inside` and `now_inside` flag each particle (same indexing as `velocities`).
OutflowMeasure MeasureOutflow(const std::vector<char>& was_inside, const std::vector<char>& now_inside,
                              const std::vector<Eigen::Vector3d>& velocities);

}  // namespace pourplan::fluid
