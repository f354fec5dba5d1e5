// The trust-region SQP (Algorithm 1), as a loop of named steps (docs/planner.md).

#include "pourplan/planner/sqp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "lm_damping.h"
#include "pourplan/common/error.h"

namespace pourplan::planner {

const char* ToString(SqpStatus status) {
  switch (status) {
    case SqpStatus::kConverged: return "converged";
    case SqpStatus::kIterationLimit: return "iteration_limit";
    case SqpStatus::kInfeasible: return "infeasible";
    case SqpStatus::kUserStop: return "interrupted";
    case SqpStatus::kFailed: return "failed";
  }
  return "unknown";
}

void SqpOptions::Validate() const {
  auto fail = [](const std::string& f, const std::string& e) {
    throw InputError("planner." + f + ": expected " + e);
  };
  if (max_iterations < 1 || max_iterations > 100000) fail("max_iterations", "an integer in [1, 100000]");
  if (max_penalty_updates < 0 || max_penalty_updates > 20)
    fail("max_penalty_updates", "an integer in [0, 20]");
  if (!(initial_damping > 0) || !std::isfinite(initial_damping))
    fail("initial_damping", "a finite number > 0");
  if (!(max_damping > initial_damping) || !std::isfinite(max_damping))
    fail("max_damping", "a finite number > initial_damping");
  if (!(function_tolerance > 0) || !(step_tolerance > 0) || !(constraint_tolerance > 0))
    fail("tolerances", "numbers > 0");
  if (!(initial_penalty > 0) || !(initial_al_penalty > 0) || !std::isfinite(initial_penalty) ||
      !std::isfinite(initial_al_penalty))
    fail("initial_penalty", "a finite number > 0");
  if (!(penalty_increase > 1) || !std::isfinite(penalty_increase))
    fail("penalty_increase", "a finite number > 1");
  qp.Validate();
}

std::string SqpSummary::BriefReport() const {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "SQP %s after %zu iterations (%d penalty updates): merit %.4g -> %.4g, violation %.2g m, %.3f s",
      ToString(status), iterations.size(), penalty_updates, initial_merit, final_merit, final_violation,
      total_seconds);
  return buf;
}

std::string SqpSummary::FullReport() const {
  std::string out = BriefReport() + "\n" + message + "\n";
  out +=
      " iter      merit       cost  violation    damping      ratio       step  acc  penalty  qp_it  qp_ms  "
      "cons\n";
  char buf[256];
  for (const auto& it : iterations) {
    std::snprintf(buf, sizeof buf, "%5d %10.4g %10.4g %10.3g %10.3g %10.3g %10.3g  %3s %8.3g %6d %6.2f %5d\n",
                  it.iteration, it.merit, it.cost, it.violation, it.damping, it.gain_ratio, it.step_norm,
                  it.accepted ? "yes" : "no", it.penalty, it.qp_iterations, it.qp_seconds * 1e3,
                  it.constraints);
    out += buf;
  }
  for (const auto& v : violated) {
    std::snprintf(buf, sizeof buf, "  violated: %s (%s) by %.2f mm\n", v.what.c_str(), ToString(v.kind),
                  v.violation * 1e3);
    out += buf;
  }
  std::snprintf(
      buf, sizeof buf,
      "  time: %.3f s evaluating (kinematics %.3f, rollout %.3f, costs %.3f, collision %.3f, stream %.3f), "
      "%.3f s in QPs\n",
      evaluation_seconds, timing.kinematics, timing.rollout, timing.costs, timing.collision, timing.stream,
      qp_seconds);
  out += buf;
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;
using Triplet = Eigen::Triplet<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The soft penalty of Eq. CollCons on a constraint value c (c >= 0 holds).
struct PenaltyState {
  PenaltyForm form = PenaltyForm::kL1;
  double eta = 0.0;  // L1
  double mu = 0.0;   // augmented Lagrangian
  std::unordered_map<long long, double> lambda;

  double Lambda(long long key) const {
    const auto it = lambda.find(key);
    return it == lambda.end() ? 0.0 : it->second;
  }
  // L1: eta max(0, -c). AL: min over s >= 0 of mu/2 (c - s)^2 - lambda (c - s).
  double Of(const LinearConstraint& con, double c) const {
    if (form == PenaltyForm::kL1) return eta * std::max(0.0, -c);
    const double lam = Lambda(con.key);
    if (c <= lam / mu) return -lam * c + 0.5 * mu * c * c;
    return -lam * lam / (2 * mu);
  }
  double Weight() const { return form == PenaltyForm::kL1 ? eta : mu; }
};

double Violation(const Evaluation& ev) {
  double v = 0.0;
  for (const auto& c : ev.constraints) v = std::max(v, -c.value);
  return v;
}

double Merit(const Evaluation& ev, const PenaltyState& pen) {
  double m = ev.costs.Total();
  for (const auto& c : ev.constraints) m += pen.Of(c, c.value);
  return m;
}

// gradient^T dx of a linearized constraint.
double Linear(const LinearConstraint& c, const Eigen::VectorXd& dx, int dofs) {
  double v = 0.0;
  if (c.waypoint_a >= 1) v += c.grad_a.dot(dx.segment((c.waypoint_a - 1) * dofs, dofs));
  if (c.waypoint_b >= 1) v += c.grad_b.dot(dx.segment((c.waypoint_b - 1) * dofs, dofs));
  return v;
}

void AddRowTriplets(const LinearConstraint& c, int row, int dofs, double scale, std::vector<Triplet>* t) {
  if (c.waypoint_a >= 1)
    for (int j = 0; j < dofs; ++j)
      if (c.grad_a[j] != 0.0) t->emplace_back(row, (c.waypoint_a - 1) * dofs + j, scale * c.grad_a[j]);
  if (c.waypoint_b >= 1)
    for (int j = 0; j < dofs; ++j)
      if (c.grad_b[j] != 0.0) t->emplace_back(row, (c.waypoint_b - 1) * dofs + j, scale * c.grad_b[j]);
}

// The bound rows a QP keeps: those within max(floor, factor x the last step) of binding.
constexpr double kScreenFloor = 0.05, kScreenFactor = 3.0;

class Sqp {
 public:
  Sqp(const PlanProblem& problem, const SqpOptions& options, QpSolver& qp, const IterationCallback& callback)
      : problem_(problem), options_(options), qp_(qp), callback_(callback) {}

  SqpSummary Run(Eigen::VectorXd* x) {
    const auto start = Clock::now();
    x_ = *x;
    pen_.form = problem_.options.penalty;
    pen_.eta = options_.initial_penalty;
    pen_.mu = options_.initial_al_penalty;
    ev_ = EvaluateAt(x_);
    merit_ = Merit(ev_, pen_);
    summary_.initial_merit = merit_;
    InitialDamping();
    bool stop = false;
    for (int round = 0; !stop; ++round) {
      const bool inner_converged = MinimizeAtPenalty(&stop);
      const double violation = Violation(ev_);
      if (stop) break;
      if (violation <= options_.constraint_tolerance && inner_converged) {
        SetStatus(SqpStatus::kConverged,
                  "converged: the merit changed by less than the tolerance and every "
                  "constraint holds within " +
                      Mm(options_.constraint_tolerance));
        break;
      }
      if (violation <= options_.constraint_tolerance)
        continue;  // not converged: iteration limit handled inside
      if (round >= options_.max_penalty_updates) {
        SetStatus(SqpStatus::kInfeasible, "infeasible: a constraint is still violated by " + Mm(violation) +
                                              " at the largest penalty (" + std::to_string(pen_.Weight()) +
                                              ")");
        break;
      }
      UpdatePenalty();
    }
    summary_.final_merit = merit_;
    summary_.final_violation = Violation(ev_);
    for (const auto& c : ev_.constraints) {
      if (-c.value > options_.constraint_tolerance) summary_.violated.push_back({c.what, c.kind, -c.value});
    }
    std::sort(summary_.violated.begin(), summary_.violated.end(),
              [](const auto& a, const auto& b) { return a.violation > b.violation; });
    if (summary_.violated.size() > 20) summary_.violated.resize(20);
    summary_.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    *x = x_;
    return summary_;
  }

 private:
  static std::string Mm(double m) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f mm", m * 1e3);
    return buf;
  }

  void SetStatus(SqpStatus s, const std::string& message) {
    summary_.status = s;
    summary_.message = message;
  }

  Evaluation EvaluateAt(const Eigen::VectorXd& x) {
    const auto t = Clock::now();
    EvaluationRequest request;
    request.rollout_override = options_.fixed_rollout;
    Evaluation ev = Evaluate(problem_, x, request);
    summary_.evaluation_seconds += std::chrono::duration<double>(Clock::now() - t).count();
    summary_.timing.Add(ev.timing);
    ++summary_.evaluations;
    return ev;
  }

  // Nielsen's start: k_0 = tau max diag(H).
  void InitialDamping() {
    double d = 0.0;
    for (int k = 0; k < ev_.hessian.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(ev_.hessian, k); it; ++it)
        if (it.row() == it.col()) d = std::max(d, it.value());
    scale_ = std::max(d, 1e-6);
    damping_.Reset(options_.initial_damping * scale_);
  }

  // SQP iterations at the current penalty until the merit stops falling. Returns whether it
  // converged (rather than ran out of iterations); sets *stop when the run must end.
  bool MinimizeAtPenalty(bool* stop) {
    while (true) {
      if (static_cast<int>(summary_.iterations.size()) >= options_.max_iterations) {
        SetStatus(SqpStatus::kIterationLimit, "iteration limit: " + std::to_string(options_.max_iterations) +
                                                  " QP solves without convergence");
        *stop = true;
        return false;
      }
      Eigen::VectorXd dx;
      SqpIteration row;
      const double predicted = SolveSubproblem(&dx, &row);
      if (!dx.allFinite()) {
        if (summary_.iterations.empty()) {
          SetStatus(SqpStatus::kFailed, "failed: the first QP produced no usable step");
          *stop = true;
          return false;
        }
        damping_.StepRejected();
        continue;
      }
      row.step_norm = dx.size() ? dx.lpNorm<Eigen::Infinity>() : 0.0;
      last_step_ = row.step_norm;
      bool converged = false;
      if (predicted <= 1e-12 * std::max(1.0, std::abs(merit_))) {
        // The model sees no decrease: a stationary point of the merit at this penalty.
        row.gain_ratio = 0.0;
        converged = true;
      } else {
        Evaluation candidate = EvaluateAt(x_ + dx);
        const double merit = Merit(candidate, pen_);
        const double actual = merit_ - merit;
        row.gain_ratio = actual / predicted;
        row.predicted_decrease = predicted;
        row.actual_decrease = actual;
        if (std::isfinite(merit) && row.gain_ratio > 1e-4) {
          row.accepted = true;
          x_ += dx;
          ev_ = std::move(candidate);
          merit_ = merit;
          damping_.StepAccepted(row.gain_ratio);
          if (actual < options_.function_tolerance * std::max(std::abs(merit), 1e-3) ||
              row.step_norm < options_.step_tolerance)
            converged = true;
        } else {
          damping_.StepRejected();
          if (row.step_norm < options_.step_tolerance || damping_.k() > options_.max_damping * scale_)
            converged = true;
        }
      }
      row.iteration = static_cast<int>(summary_.iterations.size()) + 1;
      row.merit = merit_;
      row.cost = ev_.costs.Total();
      row.violation = Violation(ev_);
      row.penalty = pen_.Weight();
      summary_.iterations.push_back(row);
      if (callback_ && !callback_(row)) {
        SetStatus(SqpStatus::kUserStop, "interrupted after " + std::to_string(row.iteration) + " iterations");
        *stop = true;
        return false;
      }
      if (converged) return true;
    }
  }

  // Builds and solves the damped QP at x_; returns the model's predicted merit decrease.
  double SolveSubproblem(Eigen::VectorXd* dx, SqpIteration* row) {
    const int n = problem_.num_variables(), dofs = problem_.num_dofs(), N = problem_.num_waypoints();
    const auto& cons = ev_.constraints;
    const int mc = static_cast<int>(cons.size());
    const bool l1 = pen_.form == PenaltyForm::kL1;
    const int nv = n + mc;
    const double k = damping_.k();
    row->damping = k;
    row->constraints = mc;

    std::vector<Triplet> P;
    P.reserve(static_cast<std::size_t>(ev_.hessian.nonZeros() + nv + 4 * mc * dofs * dofs));
    for (int c = 0; c < ev_.hessian.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(ev_.hessian, c); it; ++it)
        P.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
    for (int i = 0; i < n; ++i) P.emplace_back(i, i, k);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nv);
    q.head(n) = ev_.gradient;

    const Eigen::VectorXd lo = problem_.robot.LowerLimits(), hi = problem_.robot.UpperLimits();
    const Eigen::VectorXd vmax = problem_.robot.VelocityLimits() * problem_.dt();
    // Joint limits on q_i + dq_i and |q_i - q_{i-1}| <= v_max dt: 2n rows, most of them far
    // from binding. A row whose bound lies more than `screen` from dx = 0 is left out of the
    // QP; after the solve every row left out is checked, and those the step breaks are put in
    // and the QP solved again. The QP is convex, so a solution of the smaller one that meets
    // the rows left out is a solution of the whole.
    struct BoundRow {
      int v;
      bool diff;  // q_i - q_{i-1} (i > 1) rather than q_i alone
      double l, u;
    };
    std::vector<BoundRow> bounds;
    bounds.reserve(static_cast<std::size_t>(2 * n));
    for (int i = 1; i < N; ++i)
      for (int j = 0; j < dofs; ++j) {
        const int v = (i - 1) * dofs + j;
        bounds.push_back({v, false, lo[j] - x_[v], hi[j] - x_[v]});
      }
    for (int i = 1; i < N; ++i)
      for (int j = 0; j < dofs; ++j) {
        const int v = (i - 1) * dofs + j;
        const double prev = i == 1 ? problem_.q_start[j] : x_[v - dofs];
        const double dq = x_[v] - prev;
        bounds.push_back({v, i > 1, -vmax[j] - dq, vmax[j] - dq});
      }
    const double screen = std::max(kScreenFloor, kScreenFactor * last_step_);
    std::vector<char> in(bounds.size());
    for (std::size_t b = 0; b < bounds.size(); ++b) in[b] = std::min(-bounds[b].l, bounds[b].u) <= screen;
    Eigen::VectorXd sol;
    QpSummary qs;
    row->qp_iterations = 0;
    row->qp_seconds = 0.0;
    for (int attempt = 0;; ++attempt) {
      int rows = l1 ? 2 * mc : mc;
      for (char c : in) rows += c;
      std::vector<Triplet> A;
      Eigen::VectorXd l(rows), u(rows);
      int r = 0;
      for (std::size_t b = 0; b < bounds.size(); ++b) {
        if (!in[b]) continue;
        A.emplace_back(r, bounds[b].v, 1.0);
        if (bounds[b].diff) A.emplace_back(r, bounds[b].v - dofs, -1.0);
        l[r] = bounds[b].l;
        u[r] = bounds[b].u;
        ++r;
      }
      for (int c = 0; c < mc; ++c) {
        const LinearConstraint& con = cons[static_cast<std::size_t>(c)];
        const int s = n + c;
        if (l1) {
          // t >= 0 and t + a^T dx >= -c; cost eta t.
          if (attempt == 0) q[s] = pen_.eta;
          A.emplace_back(r, s, 1.0);
          l[r] = 0.0;
          u[r] = kInf;
          ++r;
          A.emplace_back(r, s, 1.0);
          AddRowTriplets(con, r, dofs, 1.0, &A);
          l[r] = -con.value;
          u[r] = kInf;
          ++r;
        } else {
          if (attempt == 0) {
            // s >= 0; cost mu/2 (c + a^T dx - s)^2 - lambda (c + a^T dx - s).
            const double lam = pen_.Lambda(con.key), mu = pen_.mu;
            const double lin = mu * con.value - lam;
            std::vector<std::pair<int, double>> a;
            if (con.waypoint_a >= 1)
              for (int j = 0; j < dofs; ++j) a.emplace_back((con.waypoint_a - 1) * dofs + j, con.grad_a[j]);
            if (con.waypoint_b >= 1)
              for (int j = 0; j < dofs; ++j) a.emplace_back((con.waypoint_b - 1) * dofs + j, con.grad_b[j]);
            for (const auto& [vi, gi] : a) {
              q[vi] += lin * gi;
              for (const auto& [vj, gj] : a) P.emplace_back(vi, vj, mu * gi * gj);
              P.emplace_back(vi, s, -mu * gi);
              P.emplace_back(s, vi, -mu * gi);
            }
            P.emplace_back(s, s, mu);
            q[s] = -lin;
          }
          A.emplace_back(r, s, 1.0);
          l[r] = 0.0;
          u[r] = kInf;
          ++r;
        }
      }
      POURPLAN_DEMAND(r == rows);
      QpProblem qp;
      qp.P.resize(nv, nv);
      qp.P.setFromTriplets(P.begin(), P.end());
      qp.q = q;
      qp.A.resize(rows, nv);
      qp.A.setFromTriplets(A.begin(), A.end());
      qp.l = l;
      qp.u = u;
      qp.block_size = dofs;
      qp.num_blocks = N - 1;
      qp.block_bandwidth = 2;
      sol = Eigen::VectorXd::Zero(nv);
      Eigen::VectorXd y;
      qs = qp_.Solve(qp, &sol, &y);
      row->qp_iterations += qs.iterations;
      row->qp_seconds += qs.seconds;
      summary_.qp_seconds += qs.seconds;
      if (qs.status == QpStatus::kNumericalFailure || qs.status == QpStatus::kPrimalInfeasible) break;
      bool broken = false;
      for (std::size_t b = 0; b < bounds.size(); ++b) {
        if (in[b]) continue;
        const BoundRow& br = bounds[b];
        const double value = sol[br.v] - (br.diff ? sol[br.v - dofs] : 0.0);
        if (value < br.l || value > br.u) {
          in[b] = 1;
          broken = true;
        }
      }
      if (!broken) break;
    }
    if (qs.status == QpStatus::kNumericalFailure || qs.status == QpStatus::kPrimalInfeasible) {
      *dx = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
      return 0.0;
    }
    *dx = sol.head(n);
    // Keep the limits exactly (ADMM meets them to its tolerance).
    for (int v = 0; v < n; ++v) {
      const int j = v % dofs;
      (*dx)[v] = std::clamp(x_[v] + (*dx)[v], lo[j], hi[j]) - x_[v];
    }
    // The model's merit at dx, undamped: f + g^T dx + dx^T H dx / 2 + penalties of the
    // linearized constraints.
    double model = ev_.costs.Total() + ev_.gradient.dot(*dx) + 0.5 * dx->dot(ev_.hessian * *dx);
    for (const auto& con : cons) model += pen_.Of(con, con.value + Linear(con, *dx, dofs));
    return merit_ - model;
  }

  // Nocedal & Wright: L1 eta grows; AL lambda <- max(0, lambda - mu c), mu grows where the
  // violation did not fall enough.
  void UpdatePenalty() {
    ++summary_.penalty_updates;
    const double violation = Violation(ev_);
    if (pen_.form == PenaltyForm::kL1) {
      pen_.eta *= options_.penalty_increase;
    } else {
      for (const auto& c : ev_.constraints) {
        const double lam = std::max(0.0, pen_.Lambda(c.key) - pen_.mu * c.value);
        if (lam > 0) {
          pen_.lambda[c.key] = lam;
        } else {
          pen_.lambda.erase(c.key);
        }
      }
      if (violation > 0.25 * last_violation_) pen_.mu *= options_.penalty_increase;
    }
    last_violation_ = violation;
    merit_ = Merit(ev_, pen_);
    damping_.Reset(options_.initial_damping * scale_);
  }

  const PlanProblem& problem_;
  const SqpOptions& options_;
  QpSolver& qp_;
  const IterationCallback& callback_;
  SqpSummary summary_;
  PenaltyState pen_;
  LmDamping damping_;
  // The last QP step's largest entry [rad]: the next QP leaves out the joint-limit and
  // velocity rows farther than a few such steps from binding (none before the first).
  double last_step_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd x_;
  Evaluation ev_;
  double merit_ = 0.0, scale_ = 1.0;
  double last_violation_ = kInf;
};

}  // namespace

SqpSummary SolveSqp(const PlanProblem& problem, Eigen::VectorXd* x, const SqpOptions& options, QpSolver& qp,
                    const IterationCallback& callback) {
  options.Validate();
  problem.Validate();
  if (x->size() != problem.num_variables())
    throw InputError("planner: expected " + std::to_string(problem.num_variables()) + " unknowns, found " +
                     std::to_string(x->size()));
  Sqp sqp(problem, options, qp, callback);
  return sqp.Run(x);
}

}  // namespace pourplan::planner
