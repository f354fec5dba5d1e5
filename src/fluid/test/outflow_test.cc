#include "pourplan/fluid/outflow.h"

#include <gtest/gtest.h>

#include "pourplan/common/error.h"

namespace pourplan::fluid {
namespace {

TEST(OutflowTest, MeanSpeedOfTheParticlesThatLeftThisStep) {
  // Five particles: two leave (speeds 1 and 3), one was already out, one enters, one stays in.
  const std::vector<char> was = {1, 1, 0, 0, 1};
  const std::vector<char> now = {0, 0, 0, 1, 1};
  const std::vector<Eigen::Vector3d> v = {{1, 0, 0}, {0, 0, -3}, {9, 9, 9}, {5, 0, 0}, {0, 7, 0}};
  const OutflowMeasure m = MeasureOutflow(was, now, v);
  EXPECT_EQ(m.left, 2);
  EXPECT_DOUBLE_EQ(m.mean_speed, 2.0);
}

TEST(OutflowTest, NoneLeftMeansZeroAndMismatchedInputIsRefused) {
  const OutflowMeasure m = MeasureOutflow({1, 0}, {1, 0}, {{1, 0, 0}, {2, 0, 0}});
  EXPECT_EQ(m.left, 0);
  EXPECT_EQ(m.mean_speed, 0.0);
  EXPECT_THROW(MeasureOutflow({1}, {1, 0}, {{1, 0, 0}, {2, 0, 0}}), InputError);
}

}  // namespace
}  // namespace pourplan::fluid
