#pragma once
/// \file
/// Tests' stand-in for a simulated pour: the samples identify would record (theta, the
/// volumes, v_out, the tables at the cup's own tilt, the pivot), made by a model's rollout.
/// Used by the model's and the identify module's tests.

#include <Eigen/Core>
#include <vector>

#include "pourplan/geometry/container_tables.h"
#include "pourplan/model/identification.h"
#include "pourplan/model/reduced_model.h"

namespace pourplan::model::test_support {

/// Pour `pour` of `truth` along `theta` (one 1/60 s step each) from `vol0`; with `pivot`,
/// the rollout takes in the centrifugal head about it and the samples record it.
inline std::vector<PourSample> RecordedRollout(const geometry::ContainerTables& tables,
                                               const ModelCoefficients& truth, int pour,
                                               const std::vector<double>& theta, double vol0,
                                               const Eigen::Vector2d* pivot = nullptr) {
  const std::vector<Eigen::Vector2d> turns =
      pivot != nullptr ? std::vector<Eigen::Vector2d>(theta.size(), *pivot) : std::vector<Eigen::Vector2d>{};
  const auto steps = Rollout(tables, truth, theta, 1.0 / 60, vol0, turns);
  std::vector<PourSample> samples;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    PourSample s;
    s.pour = pour;
    s.time = (static_cast<double>(i) + 1) / 60;
    s.dt = 1.0 / 60;
    s.theta = theta[i];
    s.vol_before = steps[i].vol_before;
    s.vol = steps[i].vol;
    const geometry::TableSample t = tables.Lookup(theta[i], s.vol_before);
    s.area = t.area_m2;
    s.dh_table = t.dh_m;
    s.v_out = steps[i].v_out;
    s.left = steps[i].v_out > 0 ? 5 : 0;
    if (pivot != nullptr) s.pivot = *pivot;
    samples.push_back(s);
  }
  return samples;
}

}  // namespace pourplan::model::test_support
