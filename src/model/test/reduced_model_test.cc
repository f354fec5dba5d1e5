#include "pourplan/model/reduced_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"

namespace pourplan::model {
namespace {

const geometry::ContainerTables& CupTables() {
  static const geometry::ContainerTables tables = geometry::ContainerTables::Build(
      geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005}));
  return tables;
}

ModelCoefficients Example() {
  ModelCoefficients m;
  m.g = {0.9, 0.3, -0.1, 0.4, 0.2, 0.1};
  return m;
}

std::vector<double> TiltRamp(int n, double to) {
  std::vector<double> theta;
  for (int i = 1; i <= n; ++i) theta.push_back(to * std::min(1.0, 1.25 * i / n));
  return theta;
}

TEST(ReducedModelTest, FeaturesFollowTheirDefinitions) {
  EXPECT_DOUBLE_EQ(BernoulliSpeed(0.01), std::sqrt(2 * kGravity * 0.01));
  EXPECT_DOUBLE_EQ(BernoulliSpeed(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(TiltFeature(DegToRad(60)), 0.0);
  EXPECT_NEAR(TiltFeature(DegToRad(120)), std::sin(DegToRad(30)), 1e-15);
  const auto r = Regressors(DegToRad(120), 0.004);
  const double s = BernoulliSpeed(0.004), w = TiltFeature(DegToRad(120));
  EXPECT_DOUBLE_EQ(r[2], s * s * s);
  EXPECT_DOUBLE_EQ(r[5], w * w * w);
}

TEST(ReducedModelTest, PourIsAMassBalance) {
  // Eq. Pred: the volume poured in each step is A v dt, and the steps add up to vol0 - vol_N.
  for (ModelForm form : {ModelForm::kPaper, ModelForm::kDischarge}) {
    ModelCoefficients m = Example();
    m.form = form;
    m.discharge = 0.7;
    const double vol0 = 0.9 * CupTables().bounding_volume();
    const auto steps = Rollout(CupTables(), m, TiltRamp(300, DegToRad(130)), 0.01, vol0);
    const double kappa = form == ModelForm::kDischarge ? 0.7 : 1.0;
    double poured = 0.0;
    int flowing = 0;
    for (const auto& s : steps) {
      poured += s.poured;
      EXPECT_GE(s.vol, 0.0);
      EXPECT_NEAR(s.vol_before - s.vol, s.poured, 1e-15);
      if (s.poured < s.vol_before) {
        EXPECT_NEAR(s.poured, kappa * s.area * s.v_out * s.dt, 1e-15);
      }
      if (s.poured > 0) ++flowing;
    }
    EXPECT_NEAR(poured, vol0 - steps.back().vol, 1e-12);
    EXPECT_GT(flowing, 50);
    // Tilted to 130 deg the cup keeps only what its tables say it can hold, give or take
    // the liquid still draining.
    EXPECT_LT(steps.back().vol, 0.5 * vol0);
  }
}

TEST(ReducedModelTest, NothingLeavesBelowCapacity) {
  const double theta = DegToRad(40);
  const double vol0 = 0.9 * CupTables().Capacity(theta);
  const auto steps = Rollout(CupTables(), Example(), std::vector<double>(100, theta), 0.01, vol0);
  EXPECT_DOUBLE_EQ(steps.back().vol, vol0);
  for (const auto& s : steps) EXPECT_EQ(s.v_out, 0.0);
}

TEST(ReducedModelTest, PartialsAtFixedVolumeMatchFiniteDifferences) {
  const ModelCoefficients m = Example();
  const double vol = 0.6 * CupTables().bounding_volume();
  for (double deg : {75.0, 95.0, 120.0, 140.0}) {
    const double theta = DegToRad(deg) + 0.0031;  // away from table nodes
    auto one = [&](double th) { return Rollout(CupTables(), m, {th}, 0.01, vol).front(); };
    const RolloutStep s = one(theta);
    ASSERT_GT(s.area, 0.0) << deg;
    const double h = 1e-5;
    const RolloutStep lo = one(theta - h), hi = one(theta + h);
    EXPECT_NEAR(s.d_v_out_d_theta, (hi.v_out - lo.v_out) / (2 * h), 1e-3 * (1 + std::abs(s.d_v_out_d_theta)))
        << deg;
    EXPECT_NEAR(s.d_area_d_theta, (hi.area - lo.area) / (2 * h), 1e-3 * (1e-4 + std::abs(s.d_area_d_theta)))
        << deg;
    EXPECT_NEAR(s.d_exit_d_theta.x(), (hi.exit.x() - lo.exit.x()) / (2 * h), 1e-4) << deg;
  }
}

TEST(ReducedModelTest, BadInputIsRefused) {
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1, 0.2}, std::vector<double>{0.01}, 1e-4), InputError);
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1}, std::vector<double>{0.0}, 1e-4), InputError);
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1}, 0.01, 1.0), InputError);
  EXPECT_THROW(ParseModelForm("cubic", "form"), InputError);
  EXPECT_EQ(ParseModelForm("discharge", "form"), ModelForm::kDischarge);
}

}  // namespace
}  // namespace pourplan::model
