#include "pourplan/model/identification.h"

#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <random>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "test/recorded_rollout.h"

namespace pourplan::model {
namespace {

// Samples made by a known model, with seeded Gaussian noise on v_out.
std::vector<PourSample> Synthetic(const ModelCoefficients& truth, double noise, unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> theta(DegToRad(60), DegToRad(150)), dh(0.0, 0.012);
  std::normal_distribution<double> err(0.0, noise);
  std::vector<PourSample> out;
  for (int i = 0; i < n; ++i) {
    PourSample s;
    s.pour = i / 100;
    s.theta = theta(rng);
    s.dh_table = dh(rng);
    s.v_out = OutflowSpeed(truth, s.theta, s.dh_table) + err(rng);
    s.left = 3;
    out.push_back(s);
  }
  return out;
}

TEST(IdentificationTest, RecoversKnownCoefficientsFromNoisySamples) {
  ModelCoefficients truth;
  truth.g = {0.8, 0.5, -0.2, 0.6, -0.3, 0.4};
  FitQuality q;
  const ModelCoefficients fit = FitModel(Synthetic(truth, 0.01, 7, 20000), ModelForm::kPaper, nullptr, &q);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(fit.g[static_cast<std::size_t>(k)], truth.g[static_cast<std::size_t>(k)], 0.05) << k;
  EXPECT_EQ(q.samples, 20000);
  EXPECT_NEAR(q.rmse, 0.01, 0.001);  // what is left is the noise
  EXPECT_GT(q.r2, 0.95);
  // Without noise the fit is exact.
  const ModelCoefficients exact = FitModel(Synthetic(truth, 0.0, 7, 500), ModelForm::kPaper);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(exact.g[static_cast<std::size_t>(k)], truth.g[static_cast<std::size_t>(k)], 1e-8);
}

TEST(IdentificationTest, OnlyOutflowSamplesAreFitted) {
  ModelCoefficients truth;
  truth.g = {1.0, 0, 0, 0.5, 0, 0};
  auto samples = Synthetic(truth, 0.0, 3, 200);
  for (int i = 0; i < 100; ++i) {
    PourSample s;
    s.theta = 1.0;
    s.v_out = 42.0;  // would spoil the fit, but nothing left in this step
    s.left = 0;
    samples.push_back(s);
  }
  const ModelCoefficients fit = FitModel(samples, ModelForm::kPaper);
  EXPECT_NEAR(fit.g[0], 1.0, 1e-8);
  EXPECT_THROW(FitModel(std::vector<PourSample>(5), ModelForm::kPaper), InputError);
}

// Pours "simulated" by a model: the samples record what a simulated pour does (theta, the
// volumes, v_out, the tables at the cup's own tilt), from tilt ramps of different rates.
// With `pivots`, the pours turn alternately about the lip and about a point at half height
// on the axis, and the samples record it.
std::vector<PourSample> PoursOf(const ModelCoefficients& truth, const geometry::ContainerTables& tables,
                                bool pivots = false) {
  std::vector<PourSample> samples;
  for (int pour = 0; pour < 4; ++pour) {
    std::vector<double> theta;
    const double ramp = 40.0 + 25 * pour;  // steps to the final tilt
    for (int i = 1; i <= 150; ++i) theta.push_back(DegToRad(95.0 + 15 * pour) * std::min(1.0, i / ramp));
    const Eigen::Vector2d pivot = pour % 2 == 0 ? Eigen::Vector2d(tables.lip_radius(), tables.height())
                                                : Eigen::Vector2d(0.0, 0.5 * tables.height());
    const std::vector<PourSample> one = test_support::RecordedRollout(
        tables, truth, pour, theta, (0.5 + 0.1 * pour) * tables.bounding_volume(), pivots ? &pivot : nullptr);
    samples.insert(samples.end(), one.begin(), one.end());
  }
  return samples;
}

const geometry::ContainerTables& CupTables() {
  static const geometry::ContainerTables tables = geometry::ContainerTables::Build(
      geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005}));
  return tables;
}

// The largest replay error of `m` over the pours of `samples`.
double WorstReplay(const ModelCoefficients& m, const std::vector<PourSample>& samples) {
  double worst = 0.0;
  std::vector<PourSample> pour;
  for (std::size_t i = 0; i <= samples.size(); ++i) {
    if (!pour.empty() && (i == samples.size() || samples[i].pour != pour.back().pour)) {
      worst = std::max(worst, ReplayVolume(CupTables(), m, pour).max_error_fraction);
      pour.clear();
    }
    if (i < samples.size()) pour.push_back(samples[i]);
  }
  return worst;
}

// The lagged liquid of the whole-pour tests: g and kappa known, no lag yet.
ModelCoefficients LaggedTruth() {
  ModelCoefficients truth;
  truth.form = ModelForm::kLagged;
  truth.g = {0.9, 0.1, 0, 0.2, 0.1, 0};
  truth.discharge = 0.6;
  truth.discharge_tilt = -0.2;
  return truth;
}

TEST(IdentificationTest, DischargeFactorIsRecoveredFromWholePours) {
  // Outflow volume 0.6 A g dt: the fitted g is exact (v_out unchanged) and the fitted kappa
  // makes the replayed volumes match.
  ModelCoefficients truth;
  truth.form = ModelForm::kDischarge;
  truth.g = {0.9, 0.1, 0, 0.2, 0.1, 0};
  truth.discharge = 0.6;
  const std::vector<PourSample> samples = PoursOf(truth, CupTables());
  const ModelCoefficients fit = FitModel(samples, ModelForm::kDischarge, &CupTables());
  EXPECT_NEAR(fit.Kappa(DegToRad(100)), 0.6, 2e-3);
  EXPECT_NEAR(fit.Kappa(DegToRad(120)), 0.6, 2e-3);
  EXPECT_NEAR(fit.g[0], 0.9, 1e-6);
  EXPECT_EQ(FitModel(samples, ModelForm::kPaper).discharge, 1.0);
  EXPECT_THROW(FitModel(samples, ModelForm::kDischarge), InputError);
}

TEST(IdentificationTest, LagIsRecoveredFromWholePours) {
  // Pours of a liquid that follows the tilt 80 ms late: the lagged fit finds the lag, g and
  // kappa, and replays the pours exactly; the discharge form (no lag) cannot.
  ModelCoefficients truth = LaggedTruth();
  truth.lag_seconds = 0.08;
  const std::vector<PourSample> samples = PoursOf(truth, CupTables());
  FitQuality q;
  const ModelCoefficients fit = FitModel(samples, ModelForm::kLagged, &CupTables(), &q);
  EXPECT_NEAR(fit.lag_seconds, 0.08, 0.004);
  EXPECT_EQ(fit.slosh_frequency, 0.0);  // a first-order liquid keeps the first-order lag
  EXPECT_NEAR(fit.Kappa(DegToRad(100)), truth.Kappa(DegToRad(100)), 0.01);
  EXPECT_NEAR(fit.Kappa(DegToRad(130)), truth.Kappa(DegToRad(130)), 0.01);
  EXPECT_NEAR(fit.g[0], 0.9, 0.01);
  EXPECT_GT(q.r2, 0.999);
  const ModelCoefficients no_lag = FitModel(samples, ModelForm::kDischarge, &CupTables());
  const double lagged_error = WorstReplay(fit, samples), direct_error = WorstReplay(no_lag, samples);
  EXPECT_LT(lagged_error, 0.005);
  EXPECT_GT(direct_error, 2 * lagged_error);
  EXPECT_THROW(EvaluateSpeed(fit, samples), InputError);  // the lag needs the tables
  const auto predicted = PredictSpeeds(fit, samples, &CupTables());
  ASSERT_EQ(predicted.size(), samples.size());
  EXPECT_LT(predicted[20].theta_liquid, samples[20].theta);  // behind the cup while it tilts
}

TEST(IdentificationTest, CentrifugalHeadIsTakenInWhereThePivotIsKnown) {
  // Pours whose liquid feels the centrifugal head of the turn, half of them turned about the
  // lip (less head) and half about the middle of the cup (more once tilted): with the
  // pivots recorded the lagged fit takes the head in and replays them; without, it cannot.
  ModelCoefficients truth = LaggedTruth();
  truth.lag_seconds = 0.05;
  truth.spin_head = 1.0;
  const std::vector<PourSample> with = PoursOf(truth, CupTables(), true);
  const ModelCoefficients fit = FitModel(with, ModelForm::kLagged, &CupTables());
  EXPECT_DOUBLE_EQ(fit.spin_head, 1.0);
  EXPECT_NEAR(fit.lag_seconds, 0.05, 0.003);
  EXPECT_EQ(fit.slosh_frequency, 0.0);
  EXPECT_LT(WorstReplay(fit, with), 0.005);
  std::vector<PourSample> without = with;
  for (auto& s : without) s.pivot.setConstant(std::numeric_limits<double>::quiet_NaN());
  const ModelCoefficients blind = FitModel(without, ModelForm::kLagged, &CupTables());
  EXPECT_DOUBLE_EQ(blind.spin_head, 0.0);
  EXPECT_GT(WorstReplay(blind, without), 2 * WorstReplay(fit, with));
  // The paper's and the discharge forms never take it in.
  EXPECT_DOUBLE_EQ(FitModel(with, ModelForm::kDischarge, &CupTables()).spin_head, 0.0);
}

TEST(IdentificationTest, SecondOrderLagIsRecoveredFromWholePours) {
  // Pours of a liquid whose tilt rings after the cup's like a damped oscillator (omega 15
  // rad/s, zeta 0.4): the fit prefers the second-order lag and finds it; the first-order
  // lag alone replays them worse.
  ModelCoefficients truth = LaggedTruth();
  truth.slosh_frequency = 15.0;
  truth.slosh_damping = 0.4;
  const std::vector<PourSample> samples = PoursOf(truth, CupTables());
  const ModelCoefficients fit = FitModel(samples, ModelForm::kLagged, &CupTables());
  EXPECT_NEAR(fit.slosh_frequency, 15.0, 1.5);
  EXPECT_NEAR(fit.slosh_damping, 0.4, 0.1);
  EXPECT_EQ(fit.lag_seconds, 0.0);
  EXPECT_LT(WorstReplay(fit, samples), 0.01);
  ModelCoefficients first_order = fit;
  first_order.slosh_frequency = 0.0;
  first_order.lag_seconds = 2 * 0.4 / 15.0;  // the same mean delay
  EXPECT_GT(WorstReplay(first_order, samples), 2 * WorstReplay(fit, samples));
  // Held to one order, the fit keeps it: the second-order lag is found again on its own, and
  // the first-order fit of the same pours has a lag and no oscillator, and replays worse.
  const ModelCoefficients second =
      FitModel(samples, ModelForm::kLagged, &CupTables(), nullptr, LagOrder::kSecond);
  EXPECT_NEAR(second.slosh_frequency, 15.0, 1.5);
  EXPECT_EQ(second.lag_seconds, 0.0);
  const ModelCoefficients first =
      FitModel(samples, ModelForm::kLagged, &CupTables(), nullptr, LagOrder::kFirst);
  EXPECT_EQ(first.slosh_frequency, 0.0);
  EXPECT_GT(first.lag_seconds, 0.0);
  EXPECT_GT(WorstReplay(first, samples), 2 * WorstReplay(second, samples));
}

TEST(IdentificationTest, HeadTermsOfKappaAreRecoveredFromWholePours) {
  // Pours of a liquid whose stream fills more of the flooded area the higher the head over
  // the lip (and less as the cup turns over): the fit takes kappa's head terms in, finds
  // kappa over the heads and tilts of the pours and replays them; the same model without
  // them does not.
  ModelCoefficients truth = LaggedTruth();
  truth.lag_seconds = 0.05;
  truth.discharge_head = 0.4;
  truth.discharge_head_tilt = 0.3;
  truth.discharge_tilt2 = -0.6;
  const std::vector<PourSample> samples = PoursOf(truth, CupTables());
  const ModelCoefficients fit = FitModel(samples, ModelForm::kLagged, &CupTables());
  EXPECT_NEAR(fit.lag_seconds, 0.05, 0.003);
  EXPECT_EQ(fit.slosh_frequency, 0.0);
  for (double theta : {DegToRad(80), DegToRad(100), DegToRad(120)}) {
    for (double s : {0.2, 0.4}) EXPECT_NEAR(fit.Kappa(theta, 0.0, s), truth.Kappa(theta, 0.0, s), 0.02);
  }
  EXPECT_LT(WorstReplay(fit, samples), 0.005);
  ModelCoefficients without = fit;
  without.discharge_head = without.discharge_head_tilt = without.discharge_tilt2 = 0.0;
  EXPECT_GT(WorstReplay(without, samples), 4 * WorstReplay(fit, samples));
}

TEST(IdentificationTest, ReplayComparesPredictedWithSimulatedVolume) {
  const geometry::ContainerTables& tables = CupTables();
  ModelCoefficients m;
  m.g = {0.9, 0.3, -0.1, 0.4, 0.2, 0.1};
  // "Simulated" samples made by the model itself: the replay matches them exactly.
  std::vector<double> theta;
  for (int i = 1; i <= 200; ++i) theta.push_back(DegToRad(130.0) * i / 200);
  const double vol0 = 0.8 * tables.bounding_volume();
  const auto steps = Rollout(tables, m, theta, 0.01, vol0);
  std::vector<PourSample> pour;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    PourSample s;
    s.time = 0.01 * static_cast<double>(i + 1);
    s.dt = 0.01;
    s.theta = theta[i];
    s.vol_before = steps[i].vol_before;
    s.vol = steps[i].vol;
    pour.push_back(s);
  }
  const VolumeReplay r = ReplayVolume(tables, m, pour);
  EXPECT_LT(r.max_error_fraction, 1e-12);
  // A model that pours half as fast is off by a measurable share.
  ModelCoefficients slow = m;
  for (double& c : slow.g) c *= 0.5;
  EXPECT_GT(ReplayVolume(tables, slow, pour).max_error_fraction, 0.05);
}

TEST(IdentificationTest, HeldOutPoursAreOneInFive) {
  int held = 0;
  for (int p = 0; p < 127; ++p) held += IsHeldOut(p, 0.2);
  EXPECT_EQ(held, 25);
  EXPECT_FALSE(IsHeldOut(0, 0.2));
  EXPECT_TRUE(IsHeldOut(4, 0.2));
  EXPECT_FALSE(IsHeldOut(4, 0.0));
}

}  // namespace
}  // namespace pourplan::model
