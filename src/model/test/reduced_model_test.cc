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
  EXPECT_DOUBLE_EQ(r[6], s * w);
  EXPECT_DOUBLE_EQ(r[7], s * w * w);
  EXPECT_DOUBLE_EQ(r[8], s * s * w);
  // g is the dot product of the coefficients with the regressors, cross terms included.
  ModelCoefficients m = Example();
  m.g[6] = 0.5, m.g[7] = -0.3, m.g[8] = 0.2;
  double dot = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k) dot += m.g[k] * r[k];
  EXPECT_NEAR(OutflowSpeed(m, DegToRad(120), 0.004), dot, 1e-15);
  EXPECT_EQ(SpeedTerms(ModelForm::kPaper), 6);
  EXPECT_EQ(SpeedTerms(ModelForm::kDischarge), 6);
  EXPECT_EQ(SpeedTerms(ModelForm::kLagged), 9);
  // kappa's lead term: the container ahead of its liquid by `lead` adds k2 lead.
  m.form = ModelForm::kLagged;
  m.discharge = 0.5;
  m.discharge_tilt = -0.2;
  m.discharge_lead = 0.3;
  EXPECT_NEAR(m.Kappa(DegToRad(120), 0.1), 0.5 - 0.2 * w + 0.03, 1e-15);
  EXPECT_DOUBLE_EQ(m.Kappa(DegToRad(120), -10.0), 0.02);  // never below 0.02
  // Its head terms: k3 s + k4 s w + k5 w^2 at the Bernoulli speed s of the head over the lip.
  m.discharge_head = 0.4;
  m.discharge_head_tilt = 0.25;
  m.discharge_tilt2 = -0.5;
  EXPECT_NEAR(m.Kappa(DegToRad(120), 0.1, 0.3), 0.5 - 0.2 * w + 0.03 + 0.12 + 0.075 * w - 0.5 * w * w, 1e-15);
  EXPECT_NEAR(m.Kappa(DegToRad(60), 0.0, 0.3), 0.5 + 0.12, 1e-15);  // w = 0 below 90 degrees
}

TEST(ReducedModelTest, PourIsAMassBalance) {
  // Eq. Pred: the volume poured in each step is A v dt, and the steps add up to vol0 - vol_N.
  for (ModelForm form : {ModelForm::kPaper, ModelForm::kDischarge, ModelForm::kLagged}) {
    ModelCoefficients m = Example();
    m.form = form;
    m.discharge = 0.7;
    m.lag_seconds = form == ModelForm::kLagged ? 0.08 : 0.0;
    if (form == ModelForm::kLagged) {
      m.discharge_lead = 0.4;  // kappa then grows while the cup leads
      m.discharge_head = 0.3;  // and with the head over the lip
    }
    const double vol0 = 0.9 * CupTables().bounding_volume();
    const auto steps = Rollout(CupTables(), m, TiltRamp(300, DegToRad(130)), 0.01, vol0);
    double poured = 0.0;
    int flowing = 0;
    for (const auto& s : steps) {
      poured += s.poured;
      EXPECT_GE(s.vol, 0.0);
      EXPECT_NEAR(s.vol_before - s.vol, s.poured, 1e-15);
      if (s.poured < s.vol_before) {
        const double kappa = form == ModelForm::kPaper ? 1.0
                                                       : 0.7 + m.discharge_lead * (s.theta - s.theta_liquid) +
                                                             m.discharge_head * BernoulliSpeed(s.dh);
        EXPECT_NEAR(s.discharge, kappa, 1e-15);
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
  // The partials are taken with the state before the step held fixed: vary only the last
  // step's tilt (the lagged form's liquid tilt then moves by the lag gain times as much).
  const double vol = 0.6 * CupTables().bounding_volume();
  // The lagged form also with the centrifugal head of a turn about the middle of the cup
  // (its turning rate, (theta_2 - theta_1) / dt, moves with the last tilt too).
  // And the lagged form with the second-order lag (its gain: 1 - e_c - zeta w e_s).
  for (int variant = 0; variant < 4; ++variant) {
    const ModelForm form = variant == 0 ? ModelForm::kPaper : ModelForm::kLagged;
    ModelCoefficients m = Example();
    m.form = form;
    m.discharge = 0.7;
    m.lag_seconds = form == ModelForm::kLagged ? 0.03 : 0.0;
    if (form == ModelForm::kLagged) {
      m.g[6] = 0.5, m.g[7] = -0.3, m.g[8] = 0.2;  // cross terms
      m.discharge_tilt = -0.2;                    // and kappa's terms in the tilt, the lead and the head
      m.discharge_lead = 0.3;
      m.discharge_head = 0.4;
      m.discharge_head_tilt = 0.25;
      m.discharge_tilt2 = 0.3;
    }
    std::vector<Eigen::Vector2d> pivot;
    if (variant == 2) {
      m.spin_head = 1.0;
      pivot.assign(2, Eigen::Vector2d(0.0, 0.5 * CupTables().height()));
    }
    if (variant == 3) {
      m.lag_seconds = 0.0;
      m.slosh_frequency = 20.0;
      m.slosh_damping = 0.5;
    }
    for (double deg : {75.0, 95.0, 120.0, 140.0}) {
      const double theta = DegToRad(deg) + 0.0031;  // away from table nodes
      // Two steps; the first leaves the lagged liquid 3 deg behind (above its capacity).
      auto last = [&](double th) {
        return Rollout(CupTables(), m, {theta - DegToRad(6), th}, 0.01, vol, pivot).back();
      };
      const RolloutStep s = last(theta);
      ASSERT_GT(s.area, 0.0) << deg;
      if (variant == 2) {
        EXPECT_GT(std::abs(s.spin_head), 1e-3) << deg;  // ~10 rad/s: millimetres of head
      }
      const double h = 1e-5;
      const RolloutStep lo = last(theta - h), hi = last(theta + h);
      EXPECT_NEAR(s.d_v_out_d_theta, (hi.v_out - lo.v_out) / (2 * h),
                  1e-3 * (1 + std::abs(s.d_v_out_d_theta)))
          << deg;
      EXPECT_NEAR(s.d_area_d_theta, (hi.area - lo.area) / (2 * h), 1e-3 * (1e-4 + std::abs(s.d_area_d_theta)))
          << deg;
      EXPECT_NEAR(s.d_exit_d_theta.x(), (hi.exit.x() - lo.exit.x()) / (2 * h), 1e-4) << deg;
      EXPECT_NEAR(s.d_discharge_d_theta, (hi.discharge - lo.discharge) / (2 * h),
                  1e-3 * (1 + std::abs(s.d_discharge_d_theta)))
          << deg;
      if (form == ModelForm::kLagged) {
        EXPECT_GT(std::abs(s.d_discharge_d_theta), 1e-3) << deg;
      }
    }
  }
}

TEST(ReducedModelTest, SpinHeadIsTheCentrifugalPotentialBetweenLipAndSurface) {
  const auto& t = CupTables();
  const double r = t.lip_radius(), omega = 3.0, k = omega * omega / (2 * kGravity);
  const Eigen::Vector2d lip(r, t.height()), middle(0.0, 0.5 * t.height());
  // Turning about the lip, the liquid R_lip away is flung back from it, at every tilt.
  for (double deg : {0.0, 60.0, 100.0, 140.0})
    EXPECT_NEAR(SpinHead(t, DegToRad(deg), omega, lip), -k * r * r, 1e-15) << deg;
  // About the middle of the cup, upright: the lip is R_lip out, the reference on the axis.
  EXPECT_NEAR(SpinHead(t, 0.0, omega, middle), k * r * r, 1e-15);
  // At 90 deg the lip is H/2 out and the reference H/2 - R_lip.
  const double x = 0.5 * t.height();
  EXPECT_NEAR(SpinHead(t, 0.5 * kPi, omega, middle), k * (x * x - (x - r) * (x - r)), 1e-12);
  EXPECT_EQ(SpinHead(t, 1.0, 0.0, middle), 0.0);  // not turning: no head
  double d_theta = 0.0, d_omega = 0.0;
  const double th = DegToRad(110), h = 1e-6;
  const double head = SpinHead(t, th, omega, middle, &d_theta, &d_omega);
  EXPECT_NEAR(d_theta, (SpinHead(t, th + h, omega, middle) - SpinHead(t, th - h, omega, middle)) / (2 * h),
              1e-8);
  EXPECT_NEAR(d_omega, 2 * head / omega, 1e-12);
  // The shifted volume raises the tables' level by the head.
  const double vol = 0.5 * t.bounding_volume(), phi = DegToRad(50) + 0.003;
  const double shifted = HeadShiftedVolume(t, phi, vol, 0.002);
  EXPECT_NEAR(t.Lookup(phi, shifted).level_m - t.Lookup(phi, vol).level_m, 0.002, 5e-5);
  EXPECT_EQ(HeadShiftedVolume(t, phi, vol, -1.0), 0.0);  // clamped to [0, |B|]
  EXPECT_EQ(HeadShiftedVolume(t, phi, vol, 1.0), t.bounding_volume());
  // The same pour turned about the middle of the cup pours sooner than about the lip; a
  // model without the head, or a pivot-free rollout, is neither.
  ModelCoefficients m = Example();
  m.form = ModelForm::kLagged;
  m.discharge = 0.7;
  m.lag_seconds = 0.05;
  m.spin_head = 1.0;
  const std::vector<double> theta = TiltRamp(100, DegToRad(120));
  const double vol0 = 0.7 * t.bounding_volume();
  auto left_after = [&](const ModelCoefficients& model, const std::vector<Eigen::Vector2d>& pivot) {
    return Rollout(t, model, theta, 0.01, vol0, pivot)[60].vol;
  };
  const std::vector<Eigen::Vector2d> about_lip(theta.size(), lip), about_middle(theta.size(), middle);
  const double plain = left_after(m, {});
  EXPECT_LT(left_after(m, about_middle), plain - 0.01 * vol0);
  EXPECT_GT(left_after(m, about_lip), plain);
  ModelCoefficients off = m;
  off.spin_head = 0.0;
  EXPECT_EQ(left_after(off, about_middle), plain);
  EXPECT_THROW(Rollout(t, m, theta, 0.01, vol0, std::vector<Eigen::Vector2d>(3, lip)), InputError);
}

TEST(ReducedModelTest, LaggedLiquidCatchesUpWithATiltAsAFirstOrderLag) {
  // The cup jumps from 0 to 100 deg and stays: the liquid's tilt follows as
  // 100 (1 - exp(-t / tau)), 63 % of the way after one tau; no lag, it is there at once.
  ModelCoefficients m = Example();
  m.form = ModelForm::kLagged;
  m.lag_seconds = 0.1;
  std::vector<double> theta(60, DegToRad(100));
  theta.front() = 0.0;
  const double vol0 = 0.5 * CupTables().bounding_volume();
  const auto steps = Rollout(CupTables(), m, theta, 0.01, vol0);
  EXPECT_EQ(steps.front().theta_liquid, 0.0);
  for (int k : {1, 10, 30}) {
    EXPECT_NEAR(steps[static_cast<std::size_t>(k)].theta_liquid,
                DegToRad(100) * (1 - std::exp(-0.01 * k / 0.1)), 1e-12)
        << k;
  }
  // While the liquid lags it pours less than the same model without the lag.
  ModelCoefficients at_once = m;
  at_once.form = ModelForm::kDischarge;
  at_once.lag_seconds = 0.0;
  const auto direct = Rollout(CupTables(), at_once, theta, 0.01, vol0);
  EXPECT_EQ(direct[1].theta_liquid, DegToRad(100));
  EXPECT_GT(steps[10].vol, direct[10].vol + 0.01 * vol0);
  EXPECT_DOUBLE_EQ(at_once.LagGain(0.01), 1.0);
  EXPECT_NEAR(m.LagGain(0.01), 1 - std::exp(-0.1), 1e-15);
}

TEST(ReducedModelTest, SecondOrderLagFollowsATiltAsADampedOscillator) {
  // The same jump with the second-order lag: phi = 100 (1 - e^{-zeta w t} (cos w_d t +
  // zeta / sqrt(1 - zeta^2) sin w_d t)), w_d = w sqrt(1 - zeta^2): it overshoots the cup's
  // tilt by e^{-pi zeta / sqrt(1 - zeta^2)} at t = pi / w_d; over-damped it never does.
  ModelCoefficients m = Example();
  m.form = ModelForm::kLagged;
  m.slosh_frequency = 15.0;
  m.slosh_damping = 0.3;
  EXPECT_TRUE(m.HasLag());
  std::vector<double> theta(100, DegToRad(100));
  theta.front() = 0.0;
  const double vol0 = 0.3 * CupTables().bounding_volume();
  const auto steps = Rollout(CupTables(), m, theta, 0.005, vol0);
  const double w = 15.0, z = 0.3, wd = w * std::sqrt(1 - z * z);
  double peak = 0.0;
  for (int k : {1, 5, 20, 60}) {
    const double t = 0.005 * k;
    const double expected =
        DegToRad(100) *
        (1 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
    EXPECT_NEAR(steps[static_cast<std::size_t>(k)].theta_liquid, expected, 1e-9) << k;
  }
  for (const auto& s : steps) peak = std::max(peak, s.theta_liquid);
  EXPECT_NEAR(peak / DegToRad(100) - 1, std::exp(-kPi * z / std::sqrt(1 - z * z)), 0.01);
  m.slosh_damping = 1.5;  // over-damped: the closed form's other branch
  double highest = 0.0;
  for (const auto& s : Rollout(CupTables(), m, theta, 0.005, vol0))
    highest = std::max(highest, s.theta_liquid);
  EXPECT_LT(highest, DegToRad(100));
  EXPECT_GT(highest, DegToRad(90));  // the slow root: e^{-0.38 w t}
  m.slosh_damping = 1.0;             // critically damped: 1 - (1 + w t) e^{-w t}
  EXPECT_NEAR(Rollout(CupTables(), m, theta, 0.005, vol0)[20].theta_liquid,
              DegToRad(100) * (1 - (1 + w * 0.1) * std::exp(-w * 0.1)), 1e-6);
}

TEST(ReducedModelTest, BadInputIsRefused) {
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1, 0.2}, std::vector<double>{0.01}, 1e-4), InputError);
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1}, std::vector<double>{0.0}, 1e-4), InputError);
  EXPECT_THROW(Rollout(CupTables(), Example(), {0.1}, 0.01, 1.0), InputError);
  EXPECT_THROW(ParseModelForm("cubic", "form"), InputError);
  EXPECT_EQ(ParseModelForm("discharge", "form"), ModelForm::kDischarge);
  EXPECT_EQ(ParseModelForm("lagged", "form"), ModelForm::kLagged);
  EXPECT_STREQ(ToString(ModelForm::kLagged), "lagged");
}

}  // namespace
}  // namespace pourplan::model
