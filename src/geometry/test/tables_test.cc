#include "pourplan/geometry/container_tables.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "closed_forms.h"
#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "test_containers.h"

namespace pourplan::geometry {
namespace {

using namespace testing;  // NOLINT: closed forms and test containers

const ContainerTables& CylinderTables() {
  static const ContainerTables tables = ContainerTables::Build(Cylinder());
  return tables;
}

TEST(TablesTest, TiltedCylinderCapacityMatchesClosedFormInBothRegimes) {
  const auto& t = CylinderTables();
  const double vb = t.bounding_volume();
  // Regime 1 (surface clear of the bottom) up to atan(H / 2R) = 56.3 deg, regime 2 beyond.
  for (double deg : {0.0, 10.0, 30.0, 50.0, 56.0, 60.0, 70.0, 80.0, 89.0, 90.0, 120.0, 180.0}) {
    const double exact = CylinderCapacity(kCylR, kCylH, DegToRad(deg));
    EXPECT_NEAR(t.Capacity(DegToRad(deg)) / vb, exact / vb, 2e-3) << deg << " deg";
  }
}

TEST(TablesTest, OverfullTiltedCylinderMatchesClosedForms) {
  // Past capacity the surface stands over the lip: level, head, the circular segment of the
  // opening below the surface and its centroid all have closed forms.
  const auto& t = CylinderTables();
  const double vb = t.bounding_volume();
  for (auto [deg, fill] : {std::pair{30.0, 0.95}, {45.0, 0.8}, {20.0, 0.99}, {40.0, 0.9}}) {
    const double theta = DegToRad(deg);
    const double vol = fill * vb;
    const double za = CylinderSurfaceAxisHeight(kCylR, kCylH, theta, vol);
    const double level = za * std::cos(theta);
    const double lip = kCylH * std::cos(theta) - kCylR * std::sin(theta);
    const double u1 = (kCylH - za) / std::tan(theta);
    const double area = DiskSegment(kCylR, u1);
    const double ubar = DiskMoment(kCylR, u1) / area;
    const TableSample s = t.Lookup(theta, vol);
    EXPECT_NEAR(s.level_m, level, 1e-4) << deg;
    EXPECT_NEAR(s.dh_m, level - lip, 1e-4) << deg;
    EXPECT_NEAR(s.area_m2 / (kPi * kCylR * kCylR), area / (kPi * kCylR * kCylR), 0.01) << deg;
    EXPECT_NEAR(s.centroid_m.x(), ubar * std::cos(theta) + kCylH * std::sin(theta), 3e-4) << deg;
    EXPECT_NEAR(s.centroid_m.y(), -ubar * std::sin(theta) + kCylH * std::cos(theta), 3e-4) << deg;
  }
}

TEST(TablesTest, BelowCapacityNothingFlowsOut) {
  const auto& t = CylinderTables();
  const TableSample s = t.Lookup(DegToRad(30), 0.5 * t.bounding_volume());
  EXPECT_EQ(s.area_m2, 0.0);
  EXPECT_EQ(s.dh_m, 0.0);
  // Level of a half-full cylinder at 30 deg: the axis point at z = H/2.
  EXPECT_NEAR(s.level_m, 0.5 * kCylH * std::cos(DegToRad(30)), 1e-4);
}

TEST(TablesTest, ValuesAreMonotoneInVolume) {
  for (const Container& c : {Cylinder(), Bottle()}) {
    TableOptions o;
    o.theta_step_deg = 1.0;
    o.volume_samples = 101;
    o.slice_cells = 96;
    const ContainerTables t = ContainerTables::Build(c, o);
    for (int i = 0; i < t.theta_samples(); ++i) {
      for (int j = 1; j < t.volume_samples(); ++j) {
        ASSERT_GE(t.LevelAt(i, j), t.LevelAt(i, j - 1) - 1e-12) << c.name() << " " << i << " " << j;
        ASSERT_GE(t.DhAt(i, j), t.DhAt(i, j - 1) - 1e-12) << c.name() << " " << i << " " << j;
        ASSERT_GE(t.AreaAt(i, j), t.AreaAt(i, j - 1) - 1e-12) << c.name() << " " << i << " " << j;
      }
    }
  }
}

TEST(TablesTest, BottleHoldsWaterInItsShoulderWhereAPlaneCutSaysItSpills) {
  // At 100 deg the neck points slightly down: its lip is below the neck's entry, but the
  // body's shoulder is a pocket below both. A plane through the lowest rim point would keep
  // only what lies under the lip's height; the flood keeps the pocket full up to the entry.
  const Container c = Bottle();
  TableOptions o;
  o.slice_cells = 192;
  const ContainerTables t = ContainerTables::Build(c, o);
  for (double deg : {95.0, 100.0, 105.0}) {
    const double theta = DegToRad(deg);
    const double st = std::sin(theta), ct = std::cos(theta);
    const double lip = t.LipLevel(theta);
    // Plane-cut volume under the lip's height, by direct integration over z-slices.
    double plane = 0.0;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const double z = (k + 0.5) * c.height() / n;
      plane += DiskSegment(c.RadiusAt(z), (z * ct - lip) / st) * c.height() / n;
    }
    // The flood spills at the neck entry (r 0.012, z 0.13).
    const double entry = -0.012 * st + 0.13 * ct;
    EXPECT_NEAR(t.SpillLevelAt(static_cast<int>(deg)), entry, 2e-4) << deg;
    EXPECT_GT(lip, -1.0);
    EXPECT_GT(t.Capacity(theta), plane + 0.01 * c.bounding_volume()) << deg;
    // And no outflow at any table volume up to that capacity, outflow past it.
    const int i = static_cast<int>(deg);
    for (int j = 0; j < t.volume_samples(); ++j) {
      const double vol = j * t.volume_step();
      if (vol <= t.CapacityAt(i)) {
        EXPECT_EQ(t.AreaAt(i, j), 0.0) << deg << " " << j;
        EXPECT_EQ(t.DhAt(i, j), 0.0) << deg << " " << j;
      } else if (vol > t.CapacityAt(i) + t.volume_step()) {
        EXPECT_GT(t.AreaAt(i, j), 0.0) << deg << " " << j;
        EXPECT_GT(t.DhAt(i, j), 0.0) << deg << " " << j;
      }
    }
  }
}

TEST(TablesTest, DerivativesMatchFiniteDifferences) {
  const auto& t = CylinderTables();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.02, 0.98);
  for (int trial = 0; trial < 200; ++trial) {
    // Points inside a table cell, away from its edges, where the interpolant is smooth.
    const int i = static_cast<int>(u(rng) * (t.theta_samples() - 2));
    const int j = static_cast<int>(u(rng) * (t.volume_samples() - 2));
    const double theta = (i + 0.1 + 0.8 * u(rng)) * t.theta_step();
    const double vol = (j + 0.1 + 0.8 * u(rng)) * t.volume_step();
    const TableSample s = t.Lookup(theta, vol);
    // The interpolant is linear along each axis inside a cell, so a step of a few percent of
    // the cell keeps the difference exact up to rounding.
    const double et = 0.05 * t.theta_step(), ev = 0.05 * t.volume_step();
    const TableSample tp = t.Lookup(theta + et, vol), tm = t.Lookup(theta - et, vol);
    const TableSample vp = t.Lookup(theta, vol + ev), vm = t.Lookup(theta, vol - ev);
    auto check = [&](double analytic, double plus, double minus, double eps, const char* what) {
      const double fd = (plus - minus) / (2 * eps);
      EXPECT_NEAR(analytic, fd, 1e-7 * std::abs(fd) + 1e-9) << what << " at " << theta << "," << vol;
    };
    check(s.d_level_d_theta, tp.level_m, tm.level_m, et, "dlevel/dtheta");
    check(s.d_level_d_vol, vp.level_m, vm.level_m, ev, "dlevel/dvol");
    check(s.d_dh_d_theta, tp.dh_m, tm.dh_m, et, "ddh/dtheta");
    check(s.d_dh_d_vol, vp.dh_m, vm.dh_m, ev, "ddh/dvol");
    check(s.d_area_d_theta, tp.area_m2, tm.area_m2, et, "dA/dtheta");
    check(s.d_area_d_vol, vp.area_m2, vm.area_m2, ev, "dA/dvol");
    check(s.d_centroid_d_theta.x(), tp.centroid_m.x(), tm.centroid_m.x(), et, "dex/dtheta");
    check(s.d_centroid_d_vol.y(), vp.centroid_m.y(), vm.centroid_m.y(), ev, "dez/dvol");
  }
}

TEST(TablesTest, SaveLoadRoundTripAndStaleDetection) {
  const Container c = Cylinder();
  TableOptions o;
  o.volume_samples = 21;
  o.slice_cells = 48;
  const ContainerTables t = ContainerTables::Build(c, o);
  const auto path = std::filesystem::temp_directory_path() / "pourplan_tables_roundtrip.json";
  t.Save(path);
  const auto loaded = ContainerTables::Load(path, c, o);
  ASSERT_TRUE(loaded.has_value());
  for (int i = 0; i < t.theta_samples(); ++i) {
    EXPECT_EQ(loaded->CapacityAt(i), t.CapacityAt(i));
    for (int j = 0; j < t.volume_samples(); ++j) {
      ASSERT_EQ(loaded->LevelAt(i, j), t.LevelAt(i, j));
      ASSERT_EQ(loaded->AreaAt(i, j), t.AreaAt(i, j));
    }
  }
  // Another wall thickness or other options: stale, so not reused.
  ContainerSpec spec = c.spec();
  spec.wall_thickness *= 2;
  EXPECT_FALSE(ContainerTables::Load(path, Container(spec), o).has_value());
  TableOptions o2 = o;
  o2.slice_cells = 64;
  EXPECT_FALSE(ContainerTables::Load(path, c, o2).has_value());
  // A file that is not a table file: a clear error.
  { std::ofstream(path) << "{\"format\": \"something-else\"}"; }
  try {
    (void)ContainerTables::Load(path, c, o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": field 'format': expected \"pourplan-tables\", found \"something-else\"");
  }
  { std::ofstream(path) << "{ not json"; }
  EXPECT_THROW((void)ContainerTables::Load(path, c, o), InputError);
  std::filesystem::remove(path);
}

TEST(TablesTest, OptionsAreValidated) {
  TableOptions o;
  o.theta_step_deg = 0.7;
  try {
    o.Validate();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "table options: theta_step_deg: expected a step that divides 180, found 0.700000");
  }
  o = TableOptions{};
  o.volume_samples = 2;
  EXPECT_THROW(o.Validate(), InputError);
  // Each size is bounded before any work (a build within minutes, a file within ~100 MB).
  auto message = [](const TableOptions& bad) {
    try {
      bad.Validate();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  o = TableOptions{};
  o.theta_step_deg = 0.001;
  EXPECT_EQ(message(o), "table options: theta_step_deg: expected a step in [0.1, 1] degrees, found 0.001");
  o = TableOptions{};
  o.volume_samples = 100000000;
  EXPECT_EQ(message(o), "table options: volume_samples: expected 3 to 1001, found 100000000");
  o = TableOptions{};
  o.slice_cells = 2147483647;
  EXPECT_EQ(message(o), "table options: slice_cells: expected 16 to 2048, found 2147483647");
  o = TableOptions{};
  o.theta_step_deg = 0.1;
  o.volume_samples = 1001;
  o.slice_cells = 2048;
  EXPECT_EQ(message(o), "");
}

}  // namespace
}  // namespace pourplan::geometry
