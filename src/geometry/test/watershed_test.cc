#include "watershed.h"

#include <gtest/gtest.h>

#include <cmath>

#include "closed_forms.h"
#include "pourplan/common/math.h"
#include "test_containers.h"

namespace pourplan::geometry {
namespace {

using testing::Bottle;
using testing::CylinderCapacity;
using testing::kCylH;
using testing::kCylR;

TEST(WatershedTest, CellVolumesAddUpToBoundingVolumeBeforeScaling) {
  // The grid rescales its cells to |B| exactly; check the quadrature was already close, so
  // the scale hides no geometry error.
  const Container c = Bottle();
  for (int cells : {32, 128}) {
    const SliceGrid g = BuildSliceGrid(c, cells);
    EXPECT_NEAR(g.quadrature_total / c.bounding_volume(), 1.0, 1e-4) << cells;
    double sum = 0;
    for (double w : g.weight) sum += w;
    EXPECT_NEAR(sum, c.bounding_volume(), 1e-12);
  }
}

TEST(WatershedTest, UprightCylinderLevelIsVolumeOverArea) {
  const Container c = testing::Cylinder();
  const SliceGrid g = BuildSliceGrid(c, 128);
  const LevelCurve curve = FloodAtTilt(g, 0.0, 2048);
  const double area = kPi * kCylR * kCylR;
  for (double f : {0.1, 0.37, 0.5, 0.9}) {
    const double vol = f * c.bounding_volume();
    EXPECT_NEAR(curve.LevelForVolume(vol), vol / area, 1e-5) << f;
  }
  EXPECT_NEAR(curve.capacity, c.bounding_volume(), 1e-9 * c.bounding_volume());
  EXPECT_NEAR(curve.spill_level, kCylH, 1e-12);
}

TEST(WatershedTest, CapacityConvergesAsTheSliceIsRefined) {
  const Container c = testing::Cylinder();
  for (double deg : {20.0, 50.0, 70.0}) {
    const double exact = CylinderCapacity(kCylR, kCylH, DegToRad(deg));
    double previous_error = 1e9;
    for (int cells : {32, 64, 128, 256}) {
      const LevelCurve curve = FloodAtTilt(BuildSliceGrid(c, cells), DegToRad(deg), 1024);
      const double error = std::abs(curve.capacity - exact) / c.bounding_volume();
      EXPECT_LT(error, previous_error * 1.05 + 1e-6) << deg << " deg, " << cells << " cells";
      previous_error = error;
    }
    EXPECT_LT(previous_error, 2e-3) << deg << " deg";
  }
}

TEST(WatershedTest, FloodedVolumeIsMonotoneAndEndsAtBoundingVolume) {
  const Container c = Bottle();
  const SliceGrid g = BuildSliceGrid(c, 96);
  for (double deg : {0.0, 45.0, 100.0, 170.0}) {
    const LevelCurve curve = FloodAtTilt(g, DegToRad(deg), 512);
    for (std::size_t k = 1; k < curve.volume.size(); ++k) {
      ASSERT_GE(curve.volume[k], curve.volume[k - 1]);
    }
    EXPECT_NEAR(curve.volume.back(), c.bounding_volume(), 1e-9);
    EXPECT_GE(curve.spill_level, curve.lip_level - 1e-12);
  }
}

}  // namespace
}  // namespace pourplan::geometry
