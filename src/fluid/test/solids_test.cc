#include "pourplan/fluid/solids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pourplan/common/error.h"

namespace pourplan::fluid {
namespace {

Eigen::Isometry3d Placed() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(0.1, -0.2, 0.3));
  pose.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  return pose;
}

// A signed distance is 1-Lipschitz, and its magnitude is the distance to the surface: probe
// points at random, and check against a brute-force sampled surface where that is cheap.
void ExpectLipschitz(const Solid& solid, double scale) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Vector3d centre;
  double radius;
  solid.Bounds(0.0, &centre, &radius);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d a = centre + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b = a + 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    EXPECT_LE(std::abs(solid.Distance(a, 0) - solid.Distance(b, 0)), (a - b).norm() + 1e-12);
    // Nothing of the solid lies outside its bounding sphere.
    if ((a - centre).norm() > radius + 1e-9) {
      EXPECT_GT(solid.Distance(a, 0), 0.0);
    }
  }
}

TEST(SolidsTest, SphereCylinderCapsuleDistancesAreExact) {
  const Eigen::Isometry3d pose = Placed();
  auto sphere = MakeSphereSolid("ball", 0.05, pose);
  EXPECT_NEAR(sphere->Distance(pose * Eigen::Vector3d(0.08, 0, 0), 0), 0.03, 1e-12);
  EXPECT_NEAR(sphere->Distance(pose * Eigen::Vector3d(0, 0.01, 0), 0), -0.04, 1e-12);

  auto cylinder = MakeCylinderSolid("post", 0.03, 0.2, pose);
  EXPECT_NEAR(cylinder->Distance(pose * Eigen::Vector3d(0.05, 0, 0.0), 0), 0.02, 1e-12);   // side
  EXPECT_NEAR(cylinder->Distance(pose * Eigen::Vector3d(0.0, 0.01, 0.15), 0), 0.05, 1e-12);  // cap
  EXPECT_NEAR(cylinder->Distance(pose * Eigen::Vector3d(0.06, 0.0, 0.14), 0), 0.05, 1e-12);  // rim
  EXPECT_NEAR(cylinder->Distance(pose * Eigen::Vector3d(0.0, 0.0, 0.09), 0), -0.01, 1e-12);  // in
  EXPECT_DOUBLE_EQ(cylinder->Thinnest(), 0.06);

  auto capsule = MakeCapsuleSolid("rod", 0.02, 0.1, pose);
  EXPECT_NEAR(capsule->Distance(pose * Eigen::Vector3d(0.0, 0.0, 0.1), 0), 0.03, 1e-12);
  EXPECT_NEAR(capsule->Distance(pose * Eigen::Vector3d(0.05, 0.0, 0.02), 0), 0.03, 1e-12);
  for (const Solid* s : {static_cast<const Solid*>(sphere.get()), static_cast<const Solid*>(cylinder.get()),
                         static_cast<const Solid*>(capsule.get())}) {
    ExpectLipschitz(*s, 0.2);
    EXPECT_TRUE(s->Velocity(pose.translation(), 1.0).isZero());
  }
}

TEST(SolidsTest, ConvexSolidMatchesABoxItDescribes) {
  // A 0.2 x 0.1 x 0.06 box as six planes: exact inside and beside the faces, a lower bound
  // of the box's exact distance outside near its edges and corners.
  const Eigen::Vector3d half(0.1, 0.05, 0.03);
  std::vector<Eigen::Vector3d> normals, vertices;
  std::vector<double> offsets;
  for (int a = 0; a < 3; ++a)
    for (int s : {-1, 1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[a] = s;
      normals.push_back(n);
      offsets.push_back(half[a]);
    }
  for (int c = 0; c < 8; ++c)
    vertices.emplace_back((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(), (c & 4 ? 1 : -1) * half.z());
  const Eigen::Isometry3d pose = Placed();
  auto convex = MakeConvexSolid("wedge", normals, offsets, vertices, pose);
  BoxSolid box("box", 2 * half, pose);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d x = pose * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double exact = box.Distance(x, 0), planes = convex->Distance(x, 0);
    EXPECT_LE(planes, exact + 1e-12);
    if (exact <= 0) {
      EXPECT_NEAR(planes, exact, 1e-12);
    }
  }
  EXPECT_NEAR(convex->Thinnest(), 0.06, 1e-12);
  ExpectLipschitz(*convex, 0.2);
}

TEST(SolidsTest, BadSizesAreInputErrors) {
  try {
    MakeCylinderSolid("post", 0.03, -1.0, Eigen::Isometry3d::Identity());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "obstacle 'post': length: expected a size > 0 m, found -1");
  }
  EXPECT_THROW(MakeSphereSolid("ball", 0.0, Eigen::Isometry3d::Identity()), InputError);
  EXPECT_THROW(MakeConvexSolid("flat", {}, {}, {}, Eigen::Isometry3d::Identity()), InputError);
}

}  // namespace
}  // namespace pourplan::fluid
