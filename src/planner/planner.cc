// Seeds, the SQP from each, and the choice of the plan (docs/planner.md).

#include "pourplan/planner/planner.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "pourplan/common/error.h"
#include "pourplan/common/math.h"
#include "pourplan/planner/qp_solver.h"
#include "pourplan/robot/inverse_kinematics.h"
#include "pourplan/robot/kinematics.h"
#include "terms.h"

namespace pourplan::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

// A leg of a seed: configurations along a path (consecutive ones close), traversed with
// smoothstep timing between two fractions of the duration: at rest at both ends, straight
// lines in joint space between consecutive configurations.
struct Leg {
  std::vector<Eigen::VectorXd> path;
  double from = 0.0, to = 1.0;  // fractions of the duration
};

Eigen::VectorXd PathAt(const std::vector<Eigen::VectorXd>& path, double s) {
  if (path.size() == 1) return path[0];
  const double u = std::clamp(s, 0.0, 1.0) * static_cast<double>(path.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(u), path.size() - 2);
  const double f = u - static_cast<double>(k);
  return path[k] + f * (path[k + 1] - path[k]);
}

// The seed through `legs` (in time order; between and after them the arm holds still).
Eigen::VectorXd SeedFromLegs(const PlanProblem& problem, const std::vector<Leg>& legs) {
  const int n = problem.num_waypoints();
  std::vector<Eigen::VectorXd> q(static_cast<std::size_t>(n), problem.q_start);
  for (int i = 1; i < n; ++i) {
    const double f = static_cast<double>(i) / (n - 1);
    Eigen::VectorXd at = problem.q_start;
    for (const Leg& leg : legs) {
      if (f < leg.from) break;
      at = PathAt(leg.path, Smoothstep((f - leg.from) / std::max(leg.to - leg.from, 1e-9)));
    }
    q[static_cast<std::size_t>(i)] = at;
  }
  return Unknowns(q);
}

// Where a seed pours from: the cup's lowest lip point `height` above the target's opening
// and `back` short of its centre along the pouring direction.
struct Stance {
  double height, back;
};

// The cup at tilt theta facing phi with its lowest lip point at the stance; tilting it keeps
// that lip point in place (a turn about the lip).
Eigen::Isometry3d CupPose(const PlanProblem& problem, const Eigen::Matrix3d& upright, double theta,
                          double phi, const Stance& stance) {
  const Eigen::Vector3d facing(std::cos(phi), std::sin(phi), 0.0);
  const Eigen::Vector3d hinge(-std::sin(phi), std::cos(phi), 0.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(theta, hinge).toRotationMatrix() * upright;
  const Eigen::Vector3d axis = pose.linear().col(2);
  const Eigen::Vector3d lip_dir(std::cos(theta) * facing.x(), std::cos(theta) * facing.y(), -std::sin(theta));
  const Eigen::Vector3d lip =
      problem.target_opening + Eigen::Vector3d(0, 0, stance.height) - stance.back * facing;
  pose.translation() = lip - problem.tables.height() * axis - problem.tables.lip_radius() * lip_dir;
  return pose;
}

// The smallest signed distance [m] from the bodies on the cup's link (the cup, the hand) at
// the cup pose `cup` to every obstacle, `cutoff` when none is closer: the rest of the arm is
// left out (its links moved far away), so no IK is needed.
class CupClearance {
 public:
  explicit CupClearance(const PlanProblem& problem) : problem_(problem) {
    robot::ForwardKinematics(problem.robot, problem.q_start, kin_, problem.base_pose);
    for (auto& pose : kin_.link_poses) pose.translation() += Eigen::Vector3d(0, 0, 1e3);
    grasp_inverse_ = problem.grasp.inverse();
  }
  double operator()(const Eigen::Isometry3d& cup, double cutoff) {
    kin_.link_poses[static_cast<std::size_t>(problem_.ee_link)] = cup * grasp_inverse_;
    robot::DistanceOptions options;
    options.cutoff = cutoff;
    double d = cutoff;
    for (const auto& s : robot::ComputeDistances(problem_.bodies, kin_, problem_.world, options))
      if (problem_.bodies.link(s.robot_body) == problem_.ee_link) d = std::min(d, s.distance);
    return d;
  }

 private:
  const PlanProblem& problem_;
  robot::KinematicsData kin_;
  Eigen::Isometry3d grasp_inverse_;
};

// The stances along a tilt from `pre` to `peak` (one per `kTiltSample`, from the first): at
// each tilt the nominal stance where the cup there clears every obstacle by `clearance`,
// else the lip backed off along the pouring direction (the cup's far rim swings towards the
// target as it tilts past 90 deg) by the least that does, raised in steps where backing off
// alone does not. A lip can also come closer than nominal where the obstacles leave room
// (under an overhang at small tilts), down to `closest`.
constexpr double kTiltSample = DegToRad(5.0);
std::vector<Stance> StancesAlongTilt(const PlanProblem& problem, const Eigen::Matrix3d& upright, double phi,
                                     double pre, double peak, const Stance& nominal, double closest,
                                     double clearance, bool* all_clear) {
  CupClearance cup(problem);
  const int samples = std::max(1, static_cast<int>(std::ceil((peak - pre) / kTiltSample - 1e-9)));
  std::vector<Stance> out;
  *all_clear = true;
  constexpr double kStep = 0.005, kMaxBack = 0.25, kRise = 0.02, kMaxRise = 0.10;
  for (int k = 0; k <= samples; ++k) {
    const double theta = std::min(peak, pre + k * kTiltSample);
    auto clear = [&](const Stance& s) { return cup(CupPose(problem, upright, theta, phi, s), clearance) >= clearance; };
    Stance found = nominal;
    bool ok = false;
    for (double rise = 0.0; rise <= kMaxRise + 1e-9 && !ok; rise += kRise) {
      for (double back = closest; back <= nominal.back + kMaxBack + 1e-9; back += kStep) {
        const Stance s{nominal.height + rise, back};
        if (clear(s)) {
          found = s;
          ok = true;
          break;
        }
      }
    }
    if (!ok) *all_clear = false;
    out.push_back(found);
  }
  return out;
}

// IK for the cup near `seed`: its origin at the pose's and its axis along the pose's, the
// spin about the axis left free (the cup is a solid of revolution), by damped least squares
// with the joint limits clamped and no restarts, so that a seed's path never jumps between
// branches.
bool SolveCupIk(const PlanProblem& problem, const Eigen::Isometry3d& cup, const Eigen::VectorXd& seed,
                Eigen::VectorXd* q_out) {
  const Eigen::VectorXd lo = problem.robot.LowerLimits(), hi = problem.robot.UpperLimits();
  const Eigen::Vector3d p_goal = cup.translation(), a_goal = cup.linear().col(2);
  Eigen::VectorXd q = seed;
  robot::KinematicsData kin;
  constexpr double kDamping = 0.02;
  for (int it = 0; it < 100; ++it) {
    robot::ForwardKinematics(problem.robot, q, kin, problem.base_pose);
    const auto tilt = robot::ComputeContainerTilt(problem.robot, kin, problem.ee_link, problem.grasp);
    Eigen::Matrix<double, 6, 1> r;
    r.head<3>() = p_goal - tilt.pose.translation();
    r.tail<3>() = (a_goal - tilt.axis) * 0.1;  // 0.1 m per unit of axis error
    if (r.head<3>().norm() < 5e-4 && r.tail<3>().norm() < 5e-4) {
      if ((q - seed).lpNorm<Eigen::Infinity>() > 0.6) return false;  // another branch
      *q_out = q;
      return true;
    }
    Eigen::MatrixXd J(6, problem.num_dofs());
    J.topRows<3>() = robot::PointJacobian(problem.robot, kin, problem.ee_link, tilt.pose.translation());
    const Eigen::Matrix3Xd w = robot::AngularJacobian(problem.robot, kin, problem.ee_link);
    for (int c = 0; c < problem.num_dofs(); ++c) J.block<3, 1>(3, c) = 0.1 * w.col(c).cross(tilt.axis);
    // A joint at its limit that the step pushes further is locked and the step solved again
    // without it (the redundant joints then take over).
    Eigen::VectorXd dq;
    for (int pass = 0; pass < problem.num_dofs(); ++pass) {
      const Eigen::MatrixXd JJt = J * J.transpose() + kDamping * kDamping * Eigen::MatrixXd::Identity(6, 6);
      dq = J.transpose() * JJt.ldlt().solve(r);
      const double big = dq.lpNorm<Eigen::Infinity>();
      if (big > 0.2) dq *= 0.2 / big;
      bool locked = false;
      for (int c = 0; c < problem.num_dofs(); ++c) {
        if ((q[c] + dq[c] > hi[c] - 1e-9 && dq[c] > 0) || (q[c] + dq[c] < lo[c] + 1e-9 && dq[c] < 0)) {
          if (J.col(c).isZero()) continue;
          J.col(c).setZero();
          locked = true;
        }
      }
      if (!locked) break;
    }
    q = (q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  return false;
}

// IK along the poses `pose(s)`, s = 0 .. 1 in `steps` steps, each from the last: a path in
// joint space that follows the cup's motion. Empty when a step fails.
template <typename PoseAt>
std::vector<Eigen::VectorXd> IkPath(const PlanProblem& problem, const Eigen::VectorXd& from, int steps,
                                    PoseAt pose) {
  std::vector<Eigen::VectorXd> path{from};
  for (int k = 1; k <= steps; ++k) {
    Eigen::VectorXd q;
    if (!SolveCupIk(problem, pose(static_cast<double>(k) / steps), path.back(), &q)) return {};
    path.push_back(q);
  }
  return path;
}

// From the start pose to `goal`: orientation slerped, the position along `via` (straight
// lines through the points, traversed at a speed proportional to their lengths).
std::vector<Eigen::VectorXd> ApproachPath(const PlanProblem& problem, const Eigen::Isometry3d& start,
                                          const Eigen::Isometry3d& goal, std::vector<Eigen::Vector3d> via) {
  via.insert(via.begin(), start.translation());
  via.push_back(goal.translation());
  std::vector<double> at{0.0};
  for (std::size_t k = 1; k < via.size(); ++k) at.push_back(at.back() + (via[k] - via[k - 1]).norm());
  const double length = std::max(at.back(), 1e-9);
  const Eigen::Quaterniond qa(start.linear()), qb(goal.linear());
  const int steps = 24 * static_cast<int>(via.size() - 1);
  return IkPath(problem, problem.q_start, steps, [&](double s) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = qa.slerp(s, qb).toRotationMatrix();
    const double d = s * length;
    std::size_t k = 1;
    while (k + 1 < via.size() && at[k] < d) ++k;
    const double f = std::clamp((d - at[k - 1]) / std::max(at[k] - at[k - 1], 1e-12), 0.0, 1.0);
    p.translation() = (1 - f) * via[k - 1] + f * via[k];
    return p;
  });
}

// The height [m] the cup's base must pass at to clear every obstacle whose box lies under
// the straight line between `a` and `b` (seen from above), with `clearance` to spare; -inf
// when none does.
double TravelHeight(const PlanProblem& problem, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    double clearance) {
  double top = -kInf;
  for (int i = 0; i < problem.world.size(); ++i) {
    if (problem.world.name(i) == "table") continue;
    const Eigen::AlignedBox3d box = problem.world.Bounds(i);
    for (int k = 0; k <= 32; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 32.0);
      if (p.x() > box.min().x() - clearance && p.x() < box.max().x() + clearance &&
          p.y() > box.min().y() - clearance && p.y() < box.max().y() + clearance) {
        top = std::max(top, box.max().z() + clearance);
        break;
      }
    }
  }
  return top;
}

}  // namespace

// The k-th IK seed (k = 0 ..), or with `plain` the unadjusted reference seed.
std::optional<Seed> IkSeed(const PlanProblem& problem, int k, bool plain) {
  constexpr double kSides[] = {0.0, 35.0, -35.0, 70.0, -70.0};
  robot::KinematicsData kin;
  robot::ForwardKinematics(problem.robot, problem.q_start, kin, problem.base_pose);
  const auto tilt0 = robot::ComputeContainerTilt(problem.robot, kin, problem.ee_link, problem.grasp);
  const Eigen::Matrix3d upright =
      Eigen::Quaterniond::FromTwoVectors(tilt0.axis, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      tilt0.pose.linear();
  // Pour away from the arm's base, and to either side.
  const Eigen::Vector3d base = problem.base_pose.translation();
  const double phi0 =
      std::atan2(problem.target_opening.y() - base.y(), problem.target_opening.x() - base.x());
  const double pre = DegToRad(20);
  const bool amount = problem.options.goal == GoalMode::kAmount;
  const double peak_max = amount ? DegToRad(150) : problem.options.theta_final_rad;
  // Where obstacles keep the cup from the target's opening, the pouring direction in which
  // the lip comes closest to the opening's centre with the cup clear of them at 90 deg and
  // at the peak (the side of an obstacle nearest the centre) goes first; the others follow.
  std::vector<double> phis;
  {
    CupClearance cup(problem);
    const double clearance = problem.options.collision_margin_m + 0.003;
    const double probe[] = {std::min(DegToRad(90), peak_max), peak_max};
    auto closest_back = [&](double phi_try) {
      double worst = 0.0;
      for (double theta : probe) {
        double back = 0.03;
        const double height = 0.035;
        while (back < 0.4 && cup(CupPose(problem, upright, theta, phi_try, {height, back}), clearance) < clearance)
          back += 0.005;
        worst = std::max(worst, back);
      }
      return worst;
    };
    double best_phi = phi0, best_back = plain ? 0.0 : closest_back(phi0);
    if (best_back > 0.03 + 1e-9) {
      for (int d = -70; d <= 70; d += 5) {
        const double b = closest_back(phi0 + DegToRad(d));
        if (b < best_back - 1e-9) {
          best_back = b;
          best_phi = phi0 + DegToRad(d);
        }
      }
    }
    phis.push_back(best_phi);
    for (double side : kSides) {
      const double candidate = phi0 + DegToRad(side);
      bool near = false;
      for (double p : phis) near = near || std::abs(p - candidate) < DegToRad(10);
      if (!near) phis.push_back(candidate);
    }
  }
  if (!plain && k >= static_cast<int>(phis.size())) return std::nullopt;
  const double phi = plain ? phi0 : phis[static_cast<std::size_t>(k)];
  // Stances, in order of preference: the lip over the opening (the stream's start inside the
  // rim), and low beside it, for when an obstacle keeps the cup from the space above the
  // target (the stream's arc carries the liquid in). Along the tilt each is moved back (and
  // up) where the cup there would not clear the obstacles (StancesAlongTilt). Approaches:
  // straight, and lifted over the obstacles in the way (up, across at the travel height,
  // down). Each pair is scored by how much its seed violates (collisions, the streams'
  // landing and clearance, summed); the first that violates nothing is the seed, else the
  // least violating.
  struct NamedStance {
    const char* name;
    Stance stance;
  };
  const NamedStance stances[] = {{"over", {0.08, 0.03}}, {"beside", {0.035, problem.target_radius + 0.015}}};
  const double margin = problem.options.collision_margin_m;
  EvaluationRequest check;
  check.gradients = false;
  std::vector<Eigen::VectorXd> approach, tilt;
  std::string stance_name;
  double best_score = kInf;
  for (const NamedStance& named : stances) {
    if (plain && &named != &stances[0]) break;
    bool all_clear = false;
    const std::vector<Stance> along =
        plain ? std::vector<Stance>{named.stance}
              : StancesAlongTilt(problem, upright, phi, pre, peak_max, named.stance,
                                 std::min(named.stance.back, 0.03), margin + 0.003, &all_clear);
    auto stance_at = [&](double theta) {
      const double u = std::clamp((theta - pre) / kTiltSample, 0.0, static_cast<double>(along.size() - 1));
      const auto j = std::min(static_cast<std::size_t>(u), along.size() - 1);
      const auto j1 = std::min(j + 1, along.size() - 1);
      const double f = u - static_cast<double>(j);
      return Stance{(1 - f) * along[j].height + f * along[j1].height, (1 - f) * along[j].back + f * along[j1].back};
    };
    const Eigen::Isometry3d goal = CupPose(problem, upright, pre, phi, along.front());
    std::vector<std::vector<Eigen::Vector3d>> routes{{}};
    const double travel = TravelHeight(problem, tilt0.pose.translation(), goal.translation(), margin + 0.05);
    if (!plain && travel > std::min(tilt0.pose.translation().z(), goal.translation().z())) {
      const double z = std::max(travel, tilt0.pose.translation().z());
      const Eigen::Vector3d a = tilt0.pose.translation(), b = goal.translation();
      routes.push_back({Eigen::Vector3d(a.x(), a.y(), z), Eigen::Vector3d(b.x(), b.y(), z)});
    }
    for (std::size_t r = 0; r < routes.size(); ++r) {
      auto ap = ApproachPath(problem, tilt0.pose, goal, routes[r]);
      if (ap.empty()) continue;
      // The tilt about the lip, from the approach's tilt to the largest peak, in 2.5 deg steps.
      const int tilt_steps = std::max(1, static_cast<int>(std::ceil((peak_max - pre) / DegToRad(2.5))));
      auto tp = IkPath(problem, ap.back(), tilt_steps, [&](double s) {
        const double theta = pre + s * (peak_max - pre);
        return CupPose(problem, upright, theta, phi, stance_at(theta));
      });
      if (tp.empty()) continue;
      const Evaluation ev = Evaluate(problem, SeedFromLegs(problem, {{ap, 0.0, 0.4}, {tp, 0.45, 0.9}}), check);
      double score = 0.0;
      for (const LinearConstraint& c : ev.constraints) score += std::max(0.0, -c.value);
      if (score < best_score) {
        best_score = score;
        approach = std::move(ap);
        tilt = std::move(tp);
        stance_name = std::string(named.name) + (r > 0 ? ", lifted" : "") + (plain ? ", plain" : "");
      }
      if (best_score <= 0) break;
    }
    if (best_score <= 0) break;
  }
  if (approach.empty() || tilt.empty()) return std::nullopt;
  char name[96];
  std::snprintf(name, sizeof name, "ik phi=%.0fdeg %s", RadToDeg(phi), stance_name.c_str());
  if (!amount) return Seed{name, SeedFromLegs(problem, {{approach, 0.0, 0.4}, {tilt, 0.45, 0.9}})};
  // Amount: tilt to the peak that pours about the requested volume (the reduced model
  // rolled out along each candidate), hold, come back to the approach's tilt.
  EvaluationRequest quick;
  quick.gradients = false;
  quick.constraints = false;
  double best_error = kInf;
  Eigen::VectorXd best;
  for (std::size_t j = 2; j < tilt.size(); j += 2) {
    const std::vector<Eigen::VectorXd> up(tilt.begin(), tilt.begin() + static_cast<std::ptrdiff_t>(j) + 1);
    const std::vector<Eigen::VectorXd> down(up.rbegin(), up.rend());
    const Eigen::VectorXd x = SeedFromLegs(
        problem, {{approach, 0.0, 0.35}, {up, 0.37, 0.5}, {{up.back()}, 0.5, 0.62}, {down, 0.62, 0.8}});
    const double error = std::abs(Evaluate(problem, x, quick).poured_m3 - problem.options.pour_volume_m3);
    if (error < best_error) {
      best_error = error;
      best = x;
    }
  }
  if (best.size() == 0) return std::nullopt;
  return Seed{name, best};
}

std::optional<Seed> MakeSeed(const PlanProblem& problem, int k) {
  // The held start last: it is the paper's initial trajectory, but from it the planner must
  // find the whole pour itself (with the hold after the motion it mostly settles on not
  // pouring at all); the IK seeds start from a pour.
  if (k == kSeedCandidates - 1)
    return Seed{"start", Unknowns(std::vector<Eigen::VectorXd>(static_cast<std::size_t>(problem.num_waypoints()),
                                                               problem.q_start))};
  if (k < 0 || k >= kSeedCandidates - 1) return std::nullopt;
  return IkSeed(problem, k, false);
}

std::optional<Seed> MakeReferenceSeed(const PlanProblem& problem) {
  return IkSeed(problem, 0, true);
}

std::vector<Seed> MakeSeeds(const PlanProblem& problem, int count) {
  std::vector<Seed> seeds;
  for (int k = 0; k < kSeedCandidates && static_cast<int>(seeds.size()) < count; ++k)
    if (auto s = MakeSeed(problem, k)) seeds.push_back(std::move(*s));
  return seeds;
}

const char* ToString(SeedPolicy policy) {
  return policy == SeedPolicy::kFirstGood ? "first_good" : "best";
}

void PlannerOptions::Validate() const {
  sqp.Validate();
  if (seeds < 1 || seeds > 6)
    throw InputError("planner.seeds: expected an integer in [1, 6], found " + std::to_string(seeds));
}

PlanResult Plan(const PlanProblem& problem, const PlannerOptions& options,
                const IterationCallback& callback) {
  const auto start = std::chrono::steady_clock::now();
  options.Validate();
  problem.Validate();
  const double tol = options.sqp.constraint_tolerance;
  std::atomic<bool> stopped{false};
  auto run = [&](const Seed& seed, SeedOutcome* out, Eigen::VectorXd* x) {
    out->name = seed.name;
    *x = seed.x;
    if (stopped) {
      out->skipped = true;
      return;
    }
    auto qp = MakeDefaultQpSolver(options.sqp.qp);
    IterationCallback cb = [&](const SqpIteration& it) {
      if (stopped) return false;
      if (callback && !callback(it)) {
        stopped = true;
        return false;
      }
      return true;
    };
    out->summary = SolveSqp(problem, x, options.sqp, *qp, cb);
    EvaluationRequest r;
    r.gradients = false;
    r.constraints = false;
    const Evaluation e = Evaluate(problem, *x, r);
    out->cost = e.costs.Total();
    out->costs = e.costs;
    out->poured_m3 = e.poured_m3;
    out->into_target_m3 = e.into_target_m3;
  };
  auto feasible = [&](const SeedOutcome& o) {
    return !o.skipped && o.summary.IsSolutionUsable() && o.summary.final_violation <= tol;
  };
  // Good enough to stop at: converged, feasible, landing what it pours (and the request).
  auto good = [&](const SeedOutcome& o) {
    if (!feasible(o) || o.summary.status != SqpStatus::kConverged || !(o.poured_m3 > 0)) return false;
    if (o.into_target_m3 < 0.99 * o.poured_m3) return false;
    if (problem.options.goal == GoalMode::kAmount &&
        std::abs(o.poured_m3 - problem.options.pour_volume_m3) > 0.02 * problem.fill_m3)
      return false;
    return true;
  };
  std::vector<Seed> seeds;
  std::vector<SeedOutcome> outcomes;
  std::vector<Eigen::VectorXd> xs;
  if (options.parallel) {
    seeds = MakeSeeds(problem, options.seeds);
    outcomes.resize(seeds.size());
    xs.resize(seeds.size());
    tbb::parallel_for(std::size_t{0}, seeds.size(),
                      [&](std::size_t s) { run(seeds[s], &outcomes[s], &xs[s]); });
  } else {
    // Seeds made one at a time: a good first plan saves making the others.
    // IK seeds first (as many as leave a place for the held start), then the held start.
    for (int k = 0; k < kSeedCandidates && static_cast<int>(seeds.size()) < options.seeds; ++k) {
      if (k < kSeedCandidates - 1 && static_cast<int>(seeds.size()) >= options.seeds - 1)
        k = kSeedCandidates - 1;
      auto seed = MakeSeed(problem, k);
      if (!seed) continue;
      seeds.push_back(std::move(*seed));
      outcomes.emplace_back();
      xs.emplace_back();
      run(seeds.back(), &outcomes.back(), &xs.back());
      if (stopped || (options.policy == SeedPolicy::kFirstGood && good(outcomes.back()))) break;
    }
  }
  // The first good plan (first_good), else the feasible plan of least cost, else the least
  // violation: the same choice whether the seeds ran in parallel or not.
  std::size_t best = 0;
  bool chosen = false;
  if (options.policy == SeedPolicy::kFirstGood) {
    for (std::size_t s = 0; s < outcomes.size() && !chosen; ++s)
      if (good(outcomes[s])) {
        best = s;
        chosen = true;
      }
    // Parallel runs went on past the first good seed; report them as not needed.
    for (std::size_t s = best + 1; chosen && s < outcomes.size(); ++s) outcomes[s].skipped = true;
  }
  if (!chosen) {
    auto better = [&](std::size_t a, std::size_t b) {
      const bool fa = feasible(outcomes[a]), fb = feasible(outcomes[b]);
      if (fa != fb) return fa;
      if (!fa) return outcomes[a].summary.final_violation < outcomes[b].summary.final_violation;
      return outcomes[a].cost < outcomes[b].cost;
    };
    for (std::size_t s = 1; s < outcomes.size(); ++s)
      if (!outcomes[s].skipped && better(s, best)) best = s;
  }
  PlanResult result;
  result.x = xs[best];
  result.seed = seeds[best].name;
  result.summary = outcomes[best].summary;
  result.seeds = std::move(outcomes);
  EvaluationRequest final_check;
  final_check.gradients = false;
  final_check.clearance_cutoff_m = 1.0;
  result.evaluation = Evaluate(problem, result.x, final_check);
  result.planning_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pourplan::planner
