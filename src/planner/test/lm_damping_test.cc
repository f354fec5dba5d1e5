#include "lm_damping.h"

#include <gtest/gtest.h>

namespace pourplan::planner {
namespace {

// Nielsen's rule, step by step: accept at rho = 1 shrinks k by 3; rejections grow it by nu,
// which doubles each time; an accept at rho = 0.5 keeps k and resets nu.
TEST(LmDampingTest, ExactSequenceOfAcceptsAndRejects) {
  LmDamping d(1.0);
  d.StepAccepted(1.0);
  EXPECT_DOUBLE_EQ(d.k(), 1.0 / 3.0);
  d.StepRejected();
  EXPECT_DOUBLE_EQ(d.k(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(d.nu(), 4.0);
  d.StepRejected();
  EXPECT_DOUBLE_EQ(d.k(), 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(d.nu(), 8.0);
  d.StepAccepted(0.5);
  EXPECT_DOUBLE_EQ(d.k(), 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(d.nu(), 2.0);
  d.StepAccepted(0.75);  // 1 - (0.5)^3 = 0.875
  EXPECT_DOUBLE_EQ(d.k(), 8.0 / 3.0 * 0.875);
  d.StepAccepted(0.01);  // a poor step: 1 - (-0.98)^3 > 1, k grows
  EXPECT_GT(d.k(), 8.0 / 3.0 * 0.875);
}

}  // namespace
}  // namespace pourplan::planner
