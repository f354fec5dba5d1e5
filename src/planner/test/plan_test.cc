// Plans on the demo scene and its variants: collisions, limits, landing, the amount mode,
// both penalty forms, an infeasible scene, determinism.

#include <gtest/gtest.h>

#include <cmath>

#include "demo_problem.h"
#include "pourplan/common/math.h"
#include "pourplan/planner/planner.h"

namespace pourplan::planner {
namespace {

using testing::DemoSetup;
using testing::Replace;

// The plan keeps the margin at every waypoint and at 4 states between each two (the planner
// checks 1), the joint and velocity limits everywhere.
void ExpectSafe(const PlanProblem& problem, const PlanResult& r) {
  const double margin = problem.options.collision_margin_m;
  EXPECT_GE(r.evaluation.min_clearance_m, margin - 1e-3);
  EXPECT_LE(r.evaluation.max_joint_excess, 1e-9);
  EXPECT_LE(r.evaluation.max_velocity_ratio, 1.0 + 1e-6);
  EvaluationRequest check;
  check.gradients = false;
  check.collision_substeps = 4;
  const Evaluation e = Evaluate(problem, r.x, check);
  EXPECT_GE(e.min_clearance_m, margin - 2e-3) << "between waypoints";
}

// Every step that pours sends its stream into the target's opening.
void ExpectLandsInside(const PlanProblem& problem, const PlanResult& r) {
  int pouring = 0;
  for (std::size_t i = 1; i < r.evaluation.streams.size(); ++i) {
    const auto& s = r.evaluation.streams[i];
    if (!s.pouring) continue;
    ++pouring;
    EXPECT_TRUE(s.inside) << "step " << i << " misses by " << s.miss.transpose();
    EXPECT_LT(s.miss.head<2>().norm(), problem.target_radius) << i;
    // Its slow edge too: the liquid leaving near the free surface drips from the lip's
    // lowest outer point, D, which lies on the lip's outer circle, below every other point of it.
    const auto& pose = r.evaluation.tilt[static_cast<std::size_t>(problem.WaypointOf(i))].pose;
    const Eigen::Vector3d local = pose.inverse() * s.drip;
    const double lip_h = problem.tables.height(), lip_r = problem.source_lip_outer_radius;
    EXPECT_NEAR(local.z(), lip_h, 1e-9) << "step " << i;
    EXPECT_NEAR(local.head<2>().norm(), lip_r, 1e-9) << "step " << i;
    for (int k = 0; k < 36; ++k) {
      const double a = 2 * kPi * k / 36;
      const Eigen::Vector3d other = pose * Eigen::Vector3d(lip_r * std::cos(a), lip_r * std::sin(a), lip_h);
      EXPECT_GE(other.z(), s.drip.z() - 1e-9) << "step " << i << ", lip point " << k;
    }
    const double f =
        std::min(1.0, r.evaluation.rollout[i].poured / (problem.options.flow_share * problem.fill_m3));
    if (f >= 1.0) {
      EXPECT_LT((s.drip - problem.target_opening).head<2>().norm(),
                problem.target_radius - problem.options.collision_margin_m + 1e-3)
          << "drip point of step " << i;
      // Below 90 deg the film that runs back down the cup's outside lands inside the rim too.
      if (s.film) {
        EXPECT_LT((s.film_landing - problem.target_opening).head<2>().norm(),
                  problem.target_radius - problem.options.collision_margin_m + 1e-3)
            << "film of step " << i;
      }
    }
  }
  EXPECT_GT(pouring, 5);
  EXPECT_GT(r.evaluation.poured_m3, 0.3 * problem.fill_m3);
  EXPECT_NEAR(r.evaluation.into_target_m3, r.evaluation.poured_m3, 1e-3 * problem.fill_m3);
}

bool Usable(const PlanResult& r) {
  return r.summary.status == SqpStatus::kConverged || r.summary.status == SqpStatus::kIterationLimit;
}

TEST(PlanTest, DemoSceneAroundTheBlockWithoutCollision) {
  const scene::PlanSetup setup = DemoSetup();
  const PlanResult r = Plan(setup.problem, setup.planner);
  ASSERT_TRUE(Usable(r)) << r.summary.FullReport();
  EXPECT_LE(r.summary.final_violation, 1e-3);
  ExpectSafe(setup.problem, r);
  ExpectLandsInside(setup.problem, r);
  // The guiding term: the cup ends near theta_final.
  EXPECT_NEAR(r.evaluation.tilt.back().theta, kPi / 2, DegToRad(5));
}

// Around the block in 1.2 s the joints' speed limits bind: each QP leaves out the bound rows
// far from binding and puts back any its step breaks, so the plan still keeps every limit.
TEST(PlanTest, AFastMotionKeepsTheVelocityLimitsItRunsInto) {
  const scene::PlanSetup setup =
      DemoSetup([](std::string t) { return Replace(t, "duration_s: 8.0", "duration_s: 1.2"); });
  const PlanResult r = Plan(setup.problem, setup.planner);
  ASSERT_TRUE(Usable(r)) << r.summary.FullReport();
  ExpectSafe(setup.problem, r);
  EXPECT_GT(r.evaluation.max_velocity_ratio, 0.99) << "the limits should bind in this motion";
}

TEST(PlanTest, FreeSceneEveryOutflowingStreamLandsInTheOpening) {
  const scene::PlanSetup setup = DemoSetup([](std::string t) {
    return Replace(
        t, "  - {name: block, type: box, size: [0.08, 0.30, 0.22], pose: {xyz: [0.45, -0.05, 0.11]}}\n",
        "  []\n");
  });
  const PlanResult r = Plan(setup.problem, setup.planner);
  ASSERT_TRUE(Usable(r)) << r.summary.FullReport();
  ExpectSafe(setup.problem, r);
  ExpectLandsInside(setup.problem, r);
}

TEST(PlanTest, AugmentedLagrangianConvergesToo) {
  const scene::PlanSetup setup = DemoSetup([](std::string t) {
    return Replace(t, "collision_penalty: l1", "collision_penalty: augmented_lagrangian");
  });
  ASSERT_EQ(setup.problem.options.penalty, PenaltyForm::kAugmentedLagrangian);
  const PlanResult r = Plan(setup.problem, setup.planner);
  ASSERT_TRUE(Usable(r)) << r.summary.FullReport();
  EXPECT_LE(r.summary.final_violation, 1e-3);
  ExpectSafe(setup.problem, r);
  ExpectLandsInside(setup.problem, r);
}

TEST(PlanTest, AmountModePoursTheRequestWithinTwoPercentThenStops) {
  for (double ml : {80.0, 150.0}) {
    const scene::PlanSetup setup = DemoSetup([&](std::string t) {
      return Replace(t, "planner:\n",
                     "planner:\n  goal: amount\n  pour: {millilitres: " + std::to_string(ml) + "}\n");
    });
    const PlanResult r = Plan(setup.problem, setup.planner);
    ASSERT_TRUE(Usable(r)) << r.summary.FullReport();
    const double fill = setup.problem.fill_m3;
    EXPECT_NEAR(r.evaluation.poured_m3, ml * 1e-6, 0.02 * fill) << ml;
    EXPECT_NEAR(r.evaluation.into_target_m3, r.evaluation.poured_m3, 0.01 * fill) << ml;
    // The cup ends at a tilt where what is left stays in: the last steps pour nothing. The
    // stop term is a quadratic penalty, so the tilt may settle a little past its target (which
    // is itself stop_margin, 15 deg, below the tilt that holds what is left): within 0.5 deg.
    EXPECT_LE(r.evaluation.tilt.back().theta, r.evaluation.theta_stop + DegToRad(0.5)) << ml;
    const auto& steps = r.evaluation.rollout;
    for (std::size_t i = steps.size() - 5; i < steps.size(); ++i)
      EXPECT_EQ(steps[i].poured, 0.0) << ml << " step " << i;
    ExpectSafe(setup.problem, r);
  }
}

TEST(PlanTest, ACagedCupIsReportedInfeasibleWithTheConstraintNamed) {
  // A box around the cup at the start, 0.2 m from it to every face: the velocity limits keep
  // the first sub-step (q_0 is fixed) deep inside, whatever the plan.
  const scene::PlanSetup setup = DemoSetup([](std::string t) {
    return Replace(
        t, "obstacles:\n",
        "obstacles:\n  - {name: cage, type: box, size: [0.4, 0.4, 0.4], pose: {xyz: [0.513, 0.0, 0.677]}}\n");
  });
  PlannerOptions options = setup.planner;
  options.sqp.max_iterations = 60;
  const PlanResult r = Plan(setup.problem, options);
  EXPECT_GT(r.summary.final_violation, 1e-3);
  ASSERT_FALSE(r.summary.violated.empty());
  EXPECT_NE(r.summary.violated.front().what.find("cage"), std::string::npos)
      << r.summary.violated.front().what;
}

TEST(PlanTest, DeterministicSerialOrParallel) {
  const scene::PlanSetup setup = DemoSetup();
  const PlanResult a = Plan(setup.problem, setup.planner);
  PlannerOptions parallel = setup.planner;
  parallel.parallel = true;
  const PlanResult b = Plan(setup.problem, parallel);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ((a.x - b.x).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace pourplan::planner
