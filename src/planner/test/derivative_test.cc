// Every analytic derivative of the planner against finite differences, with the liquid
// state P (and each step's turning pivot) held fixed, as the SQP's model holds it.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

#include "demo_problem.h"
#include "pourplan/planner/evaluation.h"
#include "pourplan/planner/planner.h"

namespace pourplan::planner {
namespace {

using testing::DemoSetup;
using testing::Replace;

// Worst error of `analytic` against central differences of `f` over the dofs of waypoint i.
struct Worst {
  double error = 0.0, scale = 0.0;
};

Eigen::VectorXd Perturbed(const PlanProblem& p, const Eigen::VectorXd& x, int waypoint, int dof, double h) {
  Eigen::VectorXd y = x;
  y[(waypoint - 1) * p.num_dofs() + dof] += h;
  return y;
}

// Evaluations without gradients, the liquid's pivots held at those of `ev` (P fixed).
EvaluationRequest HoldingP(const Evaluation& ev, bool constraints) {
  EvaluationRequest r;
  r.gradients = false;
  r.constraints = constraints;
  r.pivot_override = &ev.pivot;
  return r;
}

// A pouring trajectory: the first IK seed (it tilts the cup to 90 deg over the target).
Eigen::VectorXd PouringSeed(const PlanProblem& p) {
  const auto seed = MakeReferenceSeed(p);
  EXPECT_TRUE(seed.has_value());
  return seed ? seed->x : Eigen::VectorXd::Zero(p.num_variables());
}

TEST(DerivativeTest, StreamPartialsMatchFiniteDifferences) {
  const scene::PlanSetup setup = DemoSetup();
  const PlanProblem& p = setup.problem;
  const Eigen::VectorXd x = PouringSeed(p);
  const Evaluation ev = Evaluate(p, x);
  const EvaluationRequest fixed = HoldingP(ev, false);
  int checked = 0;
  double worst_miss = 0.0, worst_exit = 0.0, worst_drip = 0.0, worst_film = 0.0, worst_vel = 0.0,
         worst_weight = 0.0;
  for (int i = 1; i < p.num_waypoints(); ++i) {
    const StreamPrediction& s = ev.streams[static_cast<std::size_t>(i)];
    if (!s.pouring || !s.reaches) continue;
    ++checked;
    for (int j = 0; j < p.num_dofs(); ++j) {
      constexpr double h = 1e-6;
      const Evaluation a = Evaluate(p, Perturbed(p, x, i, j, h), fixed);
      const Evaluation b = Evaluate(p, Perturbed(p, x, i, j, -h), fixed);
      const auto& sa = a.streams[static_cast<std::size_t>(i)];
      const auto& sb = b.streams[static_cast<std::size_t>(i)];
      worst_miss = std::max(worst_miss, ((sa.miss - sb.miss) / (2 * h) - s.d_miss.col(j)).norm());
      worst_exit = std::max(worst_exit, ((sa.exit - sb.exit) / (2 * h) - s.d_exit.col(j)).norm());
      worst_drip = std::max(worst_drip, ((sa.drip - sb.drip) / (2 * h) - s.d_drip.col(j)).norm());
      worst_film =
          std::max(worst_film, ((sa.film_landing - sb.film_landing) / (2 * h) - s.d_film.col(j)).norm());
      worst_vel = std::max(worst_vel, ((sa.velocity - sb.velocity) / (2 * h) - s.d_velocity.col(j)).norm());
      worst_weight =
          std::max(worst_weight, std::abs((sa.weight - sb.weight) / (2 * h) - s.d_weight[j]) / 1e-3);
    }
  }
  ASSERT_GT(checked, 5) << "the seed should pour over several steps";
  // Units: m/rad for the miss, exit and drip point, m/s/rad for the velocity, m^2/rad over
  // 1e-3 for A.
  EXPECT_LT(worst_miss, 2e-3);
  EXPECT_LT(worst_exit, 1e-4);
  EXPECT_LT(worst_drip, 1e-4);
  EXPECT_LT(worst_film, 1e-4);
  EXPECT_LT(worst_vel, 2e-3);
  EXPECT_LT(worst_weight, 2e-3);
}

// The smooth costs' gradient with respect to the last waypoint (no later state to hold) and,
// for the smoothness alone, every waypoint.
TEST(DerivativeTest, CostGradientMatchesFiniteDifferences) {
  // No hold after the motion: its steps' volumes hang on the last waypoint (P is not fixed there).
  const scene::PlanSetup setup =
      DemoSetup([](std::string t) { return Replace(t, "planner:\n", "planner:\n  hold_after_s: 0\n"); });
  const PlanProblem& p = setup.problem;
  const Eigen::VectorXd x = PouringSeed(p);
  const Evaluation ev = Evaluate(p, x);
  const EvaluationRequest fixed = HoldingP(ev, false);
  const int last = p.num_waypoints() - 1;
  double worst = 0.0, scale = 0.0;
  for (int j = 0; j < p.num_dofs(); ++j) {
    constexpr double h = 1e-6;
    const double fd = (Evaluate(p, Perturbed(p, x, last, j, h), fixed).costs.Total() -
                       Evaluate(p, Perturbed(p, x, last, j, -h), fixed).costs.Total()) /
                      (2 * h);
    const double an = ev.gradient[(last - 1) * p.num_dofs() + j];
    worst = std::max(worst, std::abs(fd - an));
    scale = std::max(scale, std::abs(an));
  }
  EXPECT_LT(worst, 1e-4 * std::max(1.0, scale)) << "largest gradient entry " << scale;
  // The smoothness term alone, at every waypoint (it has no liquid in it).
  PlanProblem only =
      std::move(DemoSetup([](std::string t) {
                  return Replace(t, "planner:\n", "planner:\n  stream_weight: 0\n  goal_weight: 0\n");
                }).problem);
  const Evaluation e2 = Evaluate(only, x);
  double worst2 = 0.0;
  for (int i = 1; i < only.num_waypoints(); i += 7) {
    for (int j = 0; j < only.num_dofs(); ++j) {
      constexpr double h = 1e-5;
      const double fd = (SmoothCosts(only, Perturbed(only, x, i, j, h)).Total() -
                         SmoothCosts(only, Perturbed(only, x, i, j, -h)).Total()) /
                        (2 * h);
      worst2 = std::max(worst2, std::abs(fd - e2.gradient[(i - 1) * only.num_dofs() + j]));
    }
  }
  EXPECT_LT(worst2, 1e-5);
}

// The amount term's gradient is the poured volume's whole derivative (through the liquid's
// state), so it matches finite differences of the rolled-out cost at any waypoint.
TEST(DerivativeTest, AmountGradientIsTheWholeDerivative) {
  PlanProblem p =
      std::move(DemoSetup([](std::string t) {
                  return Replace(t, "planner:\n",
                                 "planner:\n  goal: amount\n  pour: {millilitres: 120}\n  stream_weight: 0\n"
                                 "  smoothness_weight: 0\n");
                }).problem);
  p.options.stop_weight = 0.0;
  const auto seed = MakeReferenceSeed(p);
  ASSERT_TRUE(seed.has_value());
  const Eigen::VectorXd x = seed->x;
  const Evaluation ev = Evaluate(p, x);
  ASSERT_GT(ev.poured_m3, 0.0);
  const EvaluationRequest fixed = HoldingP(ev, false);
  double worst = 0.0, scale = 0.0;
  int nonzero = 0;
  for (int i = 1; i < p.num_waypoints(); ++i) {
    for (int j = 0; j < p.num_dofs(); ++j) {
      constexpr double h = 1e-5;
      const double fd = (Evaluate(p, Perturbed(p, x, i, j, h), fixed).costs.Total() -
                         Evaluate(p, Perturbed(p, x, i, j, -h), fixed).costs.Total()) /
                        (2 * h);
      const double an = ev.gradient[(i - 1) * p.num_dofs() + j];
      worst = std::max(worst, std::abs(fd - an));
      scale = std::max(scale, std::abs(an));
      nonzero += an != 0.0;
    }
  }
  EXPECT_GT(nonzero, 20);
  // The tables are bilinear: the forward differences of the analytic side and the central
  // ones here differ across their kinks, a few percent of the largest entry at most.
  EXPECT_LT(worst, 0.05 * scale) << "largest entry " << scale;
}

TEST(DerivativeTest, CollisionAndStreamConstraintGradientsMatchFiniteDifferences) {
  // No hold after the motion (the hold's streams are the same formulas at the last pose, but
  // their volumes hang on the last waypoint, so P is not fixed there).
  const scene::PlanSetup setup =
      DemoSetup([](std::string t) { return Replace(t, "planner:\n", "planner:\n  hold_after_s: 0\n"); });
  const PlanProblem& p = setup.problem;
  const Eigen::VectorXd x = PouringSeed(p);
  const Evaluation ev = Evaluate(p, x);
  const EvaluationRequest fixed = HoldingP(ev, true);
  std::map<ConstraintKind, int> checked;
  double worst = 0.0;
  std::string worst_what;
  int penetrating_checked = 0;
  const std::size_t stride = std::max<std::size_t>(1, ev.constraints.size() / 16);
  for (std::size_t c = 0; c < ev.constraints.size(); c += stride) {
    const LinearConstraint& con = ev.constraints[c];
    // A stream constraint is scaled by its step's flow factor f = min(1, poured / (flow_share
    // fill)), which the linearization holds fixed by design: check those where f = 1.
    if ((con.kind == ConstraintKind::kLanding || con.kind == ConstraintKind::kStreamClearance) &&
        ev.rollout[static_cast<std::size_t>(con.waypoint_b)].poured < p.options.flow_share * p.fill_m3)
      continue;
    for (int side = 0; side < 2; ++side) {
      const int w = side == 0 ? con.waypoint_a : con.waypoint_b;
      if (w < 1) continue;
      const Eigen::VectorXd& g = side == 0 ? con.grad_a : con.grad_b;
      for (int j = 0; j < p.num_dofs(); ++j) {
        constexpr double h = 1e-6;
        double values[2] = {0, 0};
        bool found = true;
        for (int k = 0; k < 2; ++k) {
          const Evaluation e = Evaluate(p, Perturbed(p, x, w, j, k == 0 ? h : -h), fixed);
          found = false;
          for (const auto& o : e.constraints) {
            if (o.key == con.key) {
              values[k] = o.value;
              found = true;
            }
          }
          if (!found) break;
        }
        if (!found) continue;
        double e = std::abs((values[0] - values[1]) / (2 * h) - g[j]);
        // Penetrating pairs: libccd's MPR (robot/collision.cc) gives the depth and normal of
        // the contact but witness points only to mm, so their gradients hold to about 10 %.
        const bool penetrating =
            con.kind == ConstraintKind::kCollision && con.value + p.options.collision_margin_m < 0;
        if (penetrating) {
          e = std::max(0.0, e - 0.1 * g.lpNorm<Eigen::Infinity>());
          ++penetrating_checked;
        }
        if (e > worst) {
          worst = e;
          worst_what = con.what + " (" + ToString(con.kind) + ")";
        }
        ++checked[con.kind];
      }
    }
  }
  EXPECT_GT(checked[ConstraintKind::kCollision], 3);
  EXPECT_GT(checked[ConstraintKind::kLanding] + checked[ConstraintKind::kStreamClearance], 3);
  // Signed distances and the landing miss: [m/rad].
  EXPECT_LT(worst, 5e-4) << worst_what;
  EXPECT_GT(penetrating_checked, 0) << "the seed runs through the block";
}

TEST(DerivativeTest, GaussNewtonHessianIsSymmetricPositiveSemiDefinite) {
  for (const char* goal : {"paper", "amount"}) {
    PlanProblem p =
        std::move(DemoSetup([&](std::string t) {
                    if (std::string(goal) == "paper") return t;
                    return Replace(t, "planner:\n", "planner:\n  goal: amount\n  pour: {millilitres: 120}\n");
                  }).problem);
    const Eigen::VectorXd x = PouringSeed(p);
    const Evaluation ev = Evaluate(p, x);
    const Eigen::MatrixXd H = Eigen::MatrixXd(ev.hessian);
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, H.cwiseAbs().maxCoeff()))
        << goal;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (H + H.transpose()),
                                                             Eigen::EigenvaluesOnly);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-8 * eig.eigenvalues().maxCoeff()) << goal;
  }
}

}  // namespace
}  // namespace pourplan::planner
