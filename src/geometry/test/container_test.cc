#include "pourplan/geometry/container.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "test_containers.h"

namespace pourplan::geometry {
namespace {

using testing::Bottle;
using testing::Cylinder;
using testing::kCylH;
using testing::kCylR;

TEST(ContainerTest, CylinderBasics) {
  const Container c = Cylinder();
  EXPECT_DOUBLE_EQ(c.height(), kCylH);
  EXPECT_DOUBLE_EQ(c.lip_radius(), kCylR);
  EXPECT_NEAR(c.bounding_volume(), kPi * kCylR * kCylR * kCylH, 1e-15);
  EXPECT_NEAR(c.max_outer_radius(), kCylR + 0.003, 1e-12);
  EXPECT_EQ(c.content_hash().size(), 16u);
}

TEST(ContainerTest, FrustumVolumeMatchesGridIntegralOfInteriorTest) {
  // Two ways to get |B|: the closed-form frustum sum and counting interior samples.
  const Container c = Bottle();
  const int n = 120;
  const double r = c.max_inner_radius(), h = c.height();
  const double dx = 2 * r / n, dz = h / n;
  double count = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d p(-r + (i + 0.5) * dx, -r + (j + 0.5) * dx, (k + 0.5) * dz);
        if (c.InsideBoundingVolume(p)) count += 1;
      }
  EXPECT_NEAR(count * dx * dx * dz / c.bounding_volume(), 1.0, 0.01);
}

TEST(ContainerTest, SignedDistanceOfCylinderAtKnownPoints) {
  const Container c = Cylinder();
  const double t = 0.003, b = 0.004;
  EXPECT_NEAR(c.SignedDistance({0, 0, 0.06}), kCylR, 1e-12);               // interior: nearest wall
  EXPECT_NEAR(c.SignedDistance({0, 0, 0.01}), 0.01, 1e-12);                // interior: nearest base
  EXPECT_NEAR(c.SignedDistance({kCylR + t / 2, 0, 0.06}), -t / 2, 1e-12);  // in the wall
  EXPECT_NEAR(c.SignedDistance({0, 0, -b / 2}), -b / 2, 1e-12);            // in the base
  EXPECT_NEAR(c.SignedDistance({0.5, 0, 0.06}), 0.5 - kCylR - t, 1e-12);
  EXPECT_NEAR(c.SignedDistance({0, 0.3, 0.06}), 0.3 - kCylR - t, 1e-12);         // any azimuth
  EXPECT_NEAR(c.SignedDistance({0, 0, -b - 0.02}), 0.02, 1e-12);                 // below the base
  EXPECT_NEAR(c.SignedDistance({kCylR + t / 2, 0, kCylH + 0.01}), 0.01, 1e-12);  // over rim
}

TEST(ContainerTest, SignedDistanceGradientMatchesFiniteDifferences) {
  const Container c = Bottle();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.07, 0.07), uz(-0.02, 0.2);
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 100; ++trial) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    Eigen::Vector3d g;
    const double d = c.SignedDistance(p, &g);
    const double eps = 1e-7;
    Eigen::Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = eps;
      fd[a] = (c.SignedDistance(p + e) - c.SignedDistance(p - e)) / (2 * eps);
    }
    // Skip points on the medial axis, where the distance has a kink.
    if (std::abs(fd.norm() - 1.0) > 1e-4) continue;
    EXPECT_NEAR((fd - g).norm(), 0.0, 1e-5) << "at " << p.transpose() << " d " << d;
    ++checked;
  }
  EXPECT_GE(checked, 80);
}

TEST(ContainerTest, InteriorTest) {
  const Container c = Bottle();
  EXPECT_TRUE(c.InsideBoundingVolume({0, 0, 0.05}));
  EXPECT_TRUE(c.InsideBoundingVolume({0.039, 0, 0.05}));
  EXPECT_FALSE(c.InsideBoundingVolume({0.041, 0, 0.05}));
  EXPECT_FALSE(c.InsideBoundingVolume({0.02, 0, 0.15}));  // outside the neck
  EXPECT_TRUE(c.InsideBoundingVolume({0.0, 0.011, 0.15}));
  EXPECT_FALSE(c.InsideBoundingVolume({0, 0, -0.001}));
  EXPECT_FALSE(c.InsideBoundingVolume({0, 0, 0.171}));
}

TEST(ContainerTest, HashIgnoresNameButNotGeometry) {
  ContainerSpec a{"a", {{0.04, 0.0}, {0.04, 0.12}}, 0.003, 0.004};
  ContainerSpec b = a;
  b.name = "b";
  ContainerSpec c = a;
  c.wall_thickness = 0.0031;
  EXPECT_EQ(Container(a).content_hash(), Container(b).content_hash());
  EXPECT_NE(Container(a).content_hash(), Container(c).content_hash());
}

struct BadSpec {
  ContainerSpec spec;
  std::string message;
};

TEST(ContainerTest, BadSpecsThrowWithFieldAndValues) {
  const std::vector<BadSpec> cases = {
      {{"x", {{0.04, 0.0}}, 0.003, 0.004},
       "container 'x': profile: expected 2 to 1000 [r, z] points, found 1"},
      {{"x", {{0.04, 0.01}, {0.04, 0.1}}, 0.003, 0.004},
       "container 'x': profile[0]: expected the bottom edge at z = 0, found z = 0.01"},
      {{"x", {{0.04, 0.0}, {0.05, 0.1}, {0.05, 0.08}}, 0.003, 0.004},
       "container 'x': profile[2]: expected z strictly increasing (greater than 0.1), found z = 0.08"},
      {{"x", {{0.04, 0.0}, {0.0, 0.1}}, 0.003, 0.004},
       "container 'x': profile[1]: expected a lip radius > 0, found r = 0"},
      {{"x", {{0.04, 0.0}, {0.04, 0.1}}, -0.003, 0.004},
       "container 'x': wall_thickness: expected a thickness > 0 m, found -0.003"},
      {{"x", {{0.04, 0.0}, {0.04, 0.1}}, 0.003, -1.0},
       "container 'x': base_thickness: expected a thickness > 0 m, found -1"},
  };
  std::vector<BadSpec> all = cases;
  BadSpec many{{"x", {}, 0.003, 0.004},
               "container 'x': profile: expected 2 to 1000 [r, z] points, found 1001"};
  for (int i = 0; i <= 1000; ++i) many.spec.profile.emplace_back(0.04, 0.1 * i / 1000.0);
  all.push_back(many);
  for (const auto& c : all) {
    try {
      Container container(c.spec);
      ADD_FAILURE() << "no throw for: " << c.message;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

}  // namespace
}  // namespace pourplan::geometry
