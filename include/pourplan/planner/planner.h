#pragma once
/// \file
/// The planner's front door: seeds (the start pose held, and straight lines in joint space
/// through IK poses that put the cup's lip above the target), the SQP from each, the best
/// feasible plan kept. Deterministic for the same input, whether the seeds run in parallel
/// (TBB) or not.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "pourplan/planner/evaluation.h"
#include "pourplan/planner/problem.h"
#include "pourplan/planner/sqp.h"

namespace pourplan::planner {

/// One initial trajectory.
struct Seed {
  std::string name;   ///< "start", "ik phi=24deg" ...
  Eigen::VectorXd x;  ///< size problem.num_variables()
};

/// The k-th candidate seed: k = 0 .. 4 IK seeds (the cup brought to the target and tilted
/// about its lip; the first pours in the direction where obstacles let the lip come closest
/// to the opening, the others away from the base and 35 and 70 deg to either side; each
/// stance moved back or up along the tilt where the cup would touch an obstacle, the approach
/// lifted over obstacles in its way), k = kSeedCandidates - 1 the held start. None when its
/// IK path fails or k is out of range.
std::optional<Seed> MakeSeed(const PlanProblem& problem, int k);
/// The unadjusted IK seed (the lip 8 cm over the opening facing away from the base, the
/// straight approach): a pouring trajectory for tests and studies; it may collide.
std::optional<Seed> MakeReferenceSeed(const PlanProblem& problem);
inline constexpr int kSeedCandidates = 6;
/// The seeds for `problem`, `count` at most (the held start first). IK failures drop a seed.
std::vector<Seed> MakeSeeds(const PlanProblem& problem, int count);

/// Which seed's plan is kept.
enum class SeedPolicy {
  kFirstGood,  ///< the first plan (in seed order) that converges feasible, lands at least 99 %
               ///< of what it pours in the target and (amount) pours the request within 2 % of
               ///< the fill; later seeds are not run. Else the best of all.
  kBest,       ///< every seed runs; the feasible plan of least cost
};
const char* ToString(SeedPolicy policy);

struct PlannerOptions {
  SqpOptions sqp;
  int seeds = 3;  ///< initial trajectories tried at most, >= 1
  SeedPolicy policy = SeedPolicy::kFirstGood;
  bool parallel = false;  ///< run the seeds' SQPs in parallel with TBB (the same plan)
  void Validate() const;
};

struct SeedOutcome {
  std::string name;
  SqpSummary summary;
  double cost = 0.0;  ///< the smooth costs at its end
  CostValues costs;
  double poured_m3 = 0.0, into_target_m3 = 0.0;
  bool skipped = false;  ///< not run: an earlier seed's plan was good enough
};

struct PlanResult {
  Eigen::VectorXd x;               ///< the best plan's unknowns
  std::string seed;                ///< which seed it came from
  SqpSummary summary;              ///< its SQP run
  std::vector<SeedOutcome> seeds;  ///< every seed's run, in seed order
  Evaluation evaluation;           ///< the plan evaluated, clearance measured out to 1 m
  double planning_seconds = 0.0;   ///< wall time of Plan, seeds included
};

/// Plans: every seed through the SQP, then the feasible plan of least cost (or, with none
/// feasible, the one of least violation). `callback` sees the chosen seeds' iterations when
/// run serially; returning false stops the planning (status kUserStop).
PlanResult Plan(const PlanProblem& problem, const PlannerOptions& options,
                const IterationCallback& callback = {});

}  // namespace pourplan::planner
