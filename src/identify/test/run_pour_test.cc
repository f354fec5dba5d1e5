#include "pourplan/identify/run_pour.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pourplan/common/math.h"

namespace pourplan::identify {
namespace {

geometry::Container Cup() {
  return geometry::Container(geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005});
}

TEST(RunPourTest, DynamicHeadOfAFlatSurfaceIsItsHeightOverTheLip) {
  // An upright cup: the lip is at (0.04, 0, 0.12). Particles fill a flat sheet at z = 0.125
  // in the tilt plane (and one far off it, ignored).
  const geometry::Container c = Cup();
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 40; ++i) x.emplace_back(0.04 - 0.001 * i, 0.0, 0.125);
  x.emplace_back(0.03, 0.03, 0.2);
  const std::vector<char> in_b(x.size(), 1);
  EXPECT_NEAR(DynamicHead(x, in_b, Eigen::Isometry3d::Identity(), c, 0.005), 0.005, 1e-9);
  // A sloped surface z = 0.12 + 0.1 (0.04 - x) reaches the lip at exactly its height.
  for (int i = 0; i < 40; ++i) x[static_cast<std::size_t>(i)].z() = 0.12 + 0.1 * 0.001 * i;
  EXPECT_NEAR(DynamicHead(x, in_b, Eigen::Isometry3d::Identity(), c, 0.005), 0.0, 1e-9);
  // Too few bins with liquid: no estimate.
  const std::vector<Eigen::Vector3d> few = {{0.039, 0, 0.1}, {0.033, 0, 0.1}};
  EXPECT_TRUE(std::isnan(DynamicHead(few, {1, 1}, Eigen::Isometry3d::Identity(), c, 0.005)));
}

TEST(RunPourTest, ACoarsePourRecordsEveryStepAndBalancesItsVolume) {
  const geometry::Container c = Cup();
  const auto tables = geometry::ContainerTables::Build(c);
  PourSpec spec = RandomTiltPour(1, 0);
  spec.hold_seconds = 0.3;
  const PourResult r = SimulatePour(c, tables, Liquid{}, spec, 0.008);
  // One sample per 1/60 s frame, each frame one or more simulator steps.
  ASSERT_EQ(static_cast<int>(r.samples.size()),
            static_cast<int>(std::ceil(spec.total_seconds() * 60 - 1e-6)));
  EXPECT_GE(r.steps, static_cast<int>(r.samples.size()));
  for (const auto& s : r.samples) EXPECT_LE(s.dt, 1.0 / 60 + 1e-9);
  EXPECT_FALSE(r.interrupted);
  EXPECT_NEAR(r.samples.back().time, spec.total_seconds(), 1e-9);
  // The volume left the cup step by step: the first step starts from the seeded volume and
  // each starts where the last ended.
  EXPECT_DOUBLE_EQ(r.samples.front().vol_before, r.seeded_volume);
  int outflow = 0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.samples[i].vol_before, r.samples[i - 1].vol);
    if (model::IsOutflowSample(r.samples[i])) {
      ++outflow;
      EXPECT_GT(r.samples[i].v_out, 0.0);
    }
  }
  EXPECT_GT(outflow, 10);
  // Tilted past 90 deg and held, most of the liquid is out.
  EXPECT_LT(r.samples.back().vol, 0.5 * r.seeded_volume);
  EXPECT_EQ(r.final_counts.in_solid, 0);
}

TEST(RunPourTest, AStopPourIsRecordedUntilItsFlowHasStopped) {
  // Tilt to 95 deg, hold briefly, back upright: the stream stops after the return, and recording
  // runs on until no liquid has left for kQuietSeconds, then ends.
  const geometry::Container c = Cup();
  const auto tables = geometry::ContainerTables::Build(c);
  PourSpec spec;
  spec.kind = PourKind::kStop;
  spec.knot_times = {0.0, 0.5, 0.6, 1.0};
  spec.knot_thetas = {0.0, DegToRad(95), DegToRad(95), 0.0};
  spec.peak_theta = DegToRad(95);
  spec.tilt_seconds = 1.0;
  spec.hold_seconds = 0.0;
  spec.fill_fraction = 0.6;
  const PourResult r = SimulatePour(c, tables, Liquid{}, spec, 0.008);
  ASSERT_FALSE(r.samples.empty());
  double last_outflow = 0.0;
  for (const auto& s : r.samples)
    if (s.left > 0) last_outflow = s.time;
  EXPECT_GT(last_outflow, 0.6);  // the stream ran into the return
  const double end = r.samples.back().time;
  EXPECT_GE(end, spec.total_seconds() - 1e-9);
  EXPECT_GE(end - last_outflow, kQuietSeconds - 1e-9);
  EXPECT_LE(end, std::max(spec.total_seconds(), last_outflow + kQuietSeconds + 1.0 / 60) + 1e-9);
  // Some liquid poured, some is kept, and the upright cup holds what it kept.
  const double kept = r.samples.back().vol;
  EXPECT_GT(kept, 0.1 * r.seeded_volume);
  EXPECT_LT(kept, 0.9 * r.seeded_volume);
  for (const auto& s : r.samples)
    if (s.time >= last_outflow) {
      EXPECT_NEAR(s.vol, kept, 0.01 * kept);
    }
}

TEST(RunPourTest, ASmallIdentificationPredictsAHeldOutPour) {
  // Six coarse pours: fit on four, test on two (the end-to-end check CI can afford).
  const geometry::Container c = Cup();
  const auto tables = geometry::ContainerTables::Build(c);
  std::vector<model::PourSample> train, held;
  for (int i = 0; i < 6; ++i) {
    PourSpec spec = RandomTiltPour(2, i);
    spec.hold_seconds = 0.3;
    const PourResult r = SimulatePour(c, tables, Liquid{}, spec, 0.008);
    auto& into = model::IsHeldOut(i, 1.0 / 3.0) ? held : train;
    into.insert(into.end(), r.samples.begin(), r.samples.end());
  }
  model::FitQuality fit;
  const model::ModelCoefficients m = model::FitModel(train, model::ModelForm::kPaper, nullptr, &fit);
  const model::FitQuality test = model::EvaluateSpeed(m, held);
  EXPECT_GT(fit.r2, 0.0);
  EXPECT_GT(test.samples, 10);
  EXPECT_GT(test.r2, 0.0) << "held-out relative RMSE " << test.relative_rmse;
}

}  // namespace
}  // namespace pourplan::identify
