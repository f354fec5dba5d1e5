#include "pourplan/fluid/outflow.h"

#include "pourplan/common/error.h"

namespace pourplan::fluid {

OutflowMeasure MeasureOutflow(const std::vector<char>& was_inside, const std::vector<char>& now_inside,
                              const std::vector<Eigen::Vector3d>& velocities) {
  if (was_inside.size() != velocities.size() || now_inside.size() != velocities.size()) {
    throw InputError("outflow: expected one flag of each kind per particle");
  }
  OutflowMeasure m;
  double sum = 0.0;
  for (std::size_t p = 0; p < velocities.size(); ++p) {
    if (was_inside[p] && !now_inside[p]) {
      ++m.left;
      sum += velocities[p].norm();
    }
  }
  if (m.left > 0) m.mean_speed = sum / m.left;
  return m;
}

}  // namespace pourplan::fluid
