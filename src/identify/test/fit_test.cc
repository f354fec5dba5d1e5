#include "pourplan/identify/fit.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "../../model/test/recorded_rollout.h"
#include "pourplan/common/math.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/model/reduced_model.h"

namespace pourplan::identify {
namespace {

// Ten pours "simulated" by a model (tilt ramps of different rates and final tilts, fills
// 40-76 %), recorded as identify records pours: the samples and their pivot, the lip.
SampleSet PoursOf(const model::ModelCoefficients& truth) {
  SampleSet set;
  set.container = geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005};
  const geometry::Container container(set.container);
  const geometry::ContainerTables tables = geometry::ContainerTables::Build(container);
  set.container_hash = container.content_hash();
  set.dx = 0.006;
  set.runs = 10;
  for (int pour = 0; pour < set.runs; ++pour) {
    PourResult p;
    p.spec = RandomTiltPour(1, pour);
    std::vector<double> theta;
    const double ramp = 30.0 + 7 * pour, peak = DegToRad(95.0 + 5 * pour);
    for (int i = 1; i <= 120; ++i) theta.push_back(peak * std::min(1.0, i / ramp));
    const Eigen::Vector2d pivot(tables.lip_radius(), tables.height());
    const double vol0 = (0.4 + 0.04 * pour) * tables.bounding_volume();
    p.samples = model::test_support::RecordedRollout(tables, truth, pour, theta, vol0, &pivot);
    p.seeded_volume = vol0;
    set.pours.push_back(p);
  }
  return set;
}

model::ModelCoefficients Truth() {
  model::ModelCoefficients truth;
  truth.form = model::ModelForm::kLagged;
  truth.g = {0.9, 0.1, 0, 0.2, 0.1, 0};
  truth.discharge = 0.6;
  truth.discharge_tilt = -0.2;
  truth.spin_head = 1.0;
  return truth;
}

TEST(FitTest, TheLagsOrderIsChosenByTheHeldOutPours) {
  // A liquid that rings after the cup (a damped oscillator) and one that follows it late
  // (a first-order lag): each gets its own order of lag, chosen on the two held-out pours,
  // and the model file's note says which and what each order gave.
  model::ModelCoefficients ringing = Truth();
  ringing.slosh_frequency = 15.0;
  ringing.slosh_damping = 0.4;
  const scene::ModelFile a = FitModelFile(PoursOf(ringing), FitOptions{});
  const model::ModelCoefficients& la = a.Form(model::ModelForm::kLagged).coefficients;
  EXPECT_NEAR(la.slosh_frequency, 15.0, 1.5);
  EXPECT_EQ(a.held_out_runs, 2);
  EXPECT_NE(a.note.find("the second-order lag, chosen by the held-out pours"), std::string::npos) << a.note;
  EXPECT_NE(a.note.find("first-order "), std::string::npos) << a.note;
  ASSERT_TRUE(a.Form(model::ModelForm::kLagged).quality.held_out_max_volume_error.has_value());
  EXPECT_LT(*a.Form(model::ModelForm::kLagged).quality.held_out_max_volume_error, 0.01);
  EXPECT_EQ(a.Form(model::ModelForm::kLagged).quality.cross_validation_folds, kCrossValidationFolds);

  model::ModelCoefficients late = Truth();
  late.lag_seconds = 0.08;
  const scene::ModelFile b = FitModelFile(PoursOf(late), FitOptions{});
  const model::ModelCoefficients& lb = b.Form(model::ModelForm::kLagged).coefficients;
  EXPECT_EQ(lb.slosh_frequency, 0.0);
  EXPECT_NEAR(lb.lag_seconds, 0.08, 0.01);
  EXPECT_NE(b.note.find("the first-order lag, chosen by the held-out pours"), std::string::npos) << b.note;
}

}  // namespace
}  // namespace pourplan::identify
