#include "ipopt_solvers.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "pourplan/common/error.h"
#include "pourplan/planner/evaluation.h"

namespace pourplan::planner {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Sparse = Eigen::SparseMatrix<double>;
constexpr double kBig = 1e19;  // Ipopt's infinity

Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApp(double tol, int max_iter, bool quasi_newton) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", tol);
  app->Options()->SetIntegerValue("max_iter", max_iter);
  if (quasi_newton) app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Initialize();
  return app;
}

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solve_succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "solved_to_acceptable_level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible_problem_detected";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum_iterations_exceeded";
    case Ipopt::Restoration_Failed: return "restoration_failed";
    default: return "status_" + std::to_string(static_cast<int>(s));
  }
}

// ---------------------------------------------------------------------------------------
class QpNlp : public Ipopt::TNLP {
 public:
  QpNlp(const QpProblem& p, Eigen::VectorXd* x) : p_(p), x_(x), A_(p.A) {
    const Sparse lower = Sparse(p.P.triangularView<Eigen::Lower>());
    for (int c = 0; c < lower.outerSize(); ++c)
      for (Sparse::InnerIterator it(lower, c); it; ++it)
        h_.emplace_back(static_cast<int>(it.row()), c, it.value());
  }
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.P.rows());
    m = static_cast<Index>(p_.A.rows());
    nnz_jac_g = static_cast<Index>(A_.nonZeros());
    nnz_h_lag = static_cast<Index>(h_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = -kBig;
      xu[i] = kBig;
    }
    for (Index r = 0; r < m; ++r) {
      gl[r] = std::isfinite(p_.l[r]) ? p_.l[r] : -kBig;
      gu[r] = std::isfinite(p_.u[r]) ? p_.u[r] : kBig;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    f = 0.5 * v.dot(p_.P * v) + p_.q.dot(v);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    Eigen::Map<Eigen::VectorXd>(g, n) = p_.P * v + p_.q;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> v(x, n);
    Eigen::Map<Eigen::VectorXd>(g, m) = p_.A * v;
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    Index k = 0;
    for (int c = 0; c < A_.outerSize(); ++c) {
      for (Sparse::InnerIterator it(A_, c); it; ++it, ++k) {
        if (values == nullptr) {
          rows[k] = static_cast<Index>(it.row());
          cols[k] = c;
        } else {
          values[k] = it.value();
        }
      }
    }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    for (std::size_t k = 0; k < h_.size(); ++k) {
      if (values == nullptr) {
        rows[k] = h_[k].row();
        cols[k] = h_[k].col();
      } else {
        values[k] = obj_factor * h_[k].value();
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    *x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    objective = obj;
  }
  double objective = 0.0;

 private:
  const QpProblem& p_;
  Eigen::VectorXd* x_;
  Sparse A_;
  std::vector<Eigen::Triplet<double>> h_;
};

class IpoptQpSolver final : public QpSolver {
 public:
  explicit IpoptQpSolver(double tol) : tol_(tol) {}
  std::string name() const override { return "ipopt"; }
  QpSummary Solve(const QpProblem& problem, Eigen::VectorXd* x, Eigen::VectorXd*) override {
    problem.Validate();
    const auto start = std::chrono::steady_clock::now();
    auto app = MakeApp(tol_, 3000, false);
    Eigen::VectorXd out;
    Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(problem, &out);
    const auto status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    QpSummary s;
    s.status = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level
                   ? QpStatus::kSolved
                   : (status == Ipopt::Infeasible_Problem_Detected ? QpStatus::kPrimalInfeasible
                                                                   : QpStatus::kIterationLimit);
    s.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
    if (x != nullptr) *x = out;
    s.objective = nlp->objective;
    s.linear_solver = "ipopt";
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  }

 private:
  double tol_;
};

// ---------------------------------------------------------------------------------------
// The whole planning problem. Rows: velocity ((N-1) D), collision slots (states x pairs),
// landing (N-1).
class PlanNlp : public Ipopt::TNLP {
 public:
  PlanNlp(const PlanProblem& p, Eigen::VectorXd* x) : p_(p), x_(x) {
    const int dofs = p.num_dofs(), N = p.num_waypoints();
    n_ = p.num_variables();
    subs_ = p.options.collision_substeps;
    for (int b = 0; b < p.bodies.size(); ++b)
      for (int o = 0; o < p.world.size(); ++o)
        if (!p.constant_pair[static_cast<std::size_t>(b)][static_cast<std::size_t>(o)])
          pairs_[{b, o}] = static_cast<int>(pairs_.size());
    states_ = (N - 1) * (subs_ + 1);
    velocity_rows_ = (N - 1) * dofs;
    collision_rows_ = states_ * static_cast<int>(pairs_.size());
    landing_rows_ = N - 1 + p.hold_steps();  // one per rollout step, the hold's included
    m_ = velocity_rows_ + collision_rows_ + landing_rows_;
  }
  int rows() const { return m_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    const int dofs = p_.num_dofs();
    n = n_;
    m = m_;
    nnz_jac_g = 0;
    for (int i = 1; i < p_.num_waypoints(); ++i) nnz_jac_g += (i > 1 ? 2 : 1) * dofs;  // velocity
    nnz_jac_g += collision_rows_ * 2 * dofs + landing_rows_ * dofs;
    nnz_h_lag = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    const int dofs = p_.num_dofs();
    const Eigen::VectorXd lo = p_.robot.LowerLimits(), hi = p_.robot.UpperLimits();
    const Eigen::VectorXd v = p_.robot.VelocityLimits() * p_.dt();
    for (Index i = 0; i < n; ++i) {
      xl[i] = lo[i % dofs];
      xu[i] = hi[i % dofs];
    }
    int r = 0;
    for (; r < velocity_rows_; ++r) {
      gl[r] = -v[r % dofs];
      gu[r] = v[r % dofs];
    }
    for (; r < velocity_rows_ + collision_rows_; ++r) {
      gl[r] = p_.options.collision_margin_m;
      gu[r] = kBig;
    }
    for (; r < m_; ++r) {
      gl[r] = 0.0;
      gu[r] = kBig;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    Eigen::Map<Eigen::VectorXd>(x, n) = *x_;
    return true;
  }
  bool eval_f(Index n, const Number* x, bool new_x, Number& f) override {
    Update(x, n, new_x);
    f = ev_.costs.Total();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* g) override {
    Update(x, n, new_x);
    Eigen::Map<Eigen::VectorXd>(g, n) = ev_.gradient;
    return true;
  }
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    Update(x, n, new_x);
    const int dofs = p_.num_dofs();
    int r = 0;
    for (int i = 1; i < p_.num_waypoints(); ++i)
      for (int j = 0; j < dofs; ++j, ++r)
        g[r] = ev_.q[static_cast<std::size_t>(i)][j] - ev_.q[static_cast<std::size_t>(i - 1)][j];
    const double cap = p_.options.collision_margin_m + p_.options.collision_check_distance_m;
    for (; r < velocity_rows_ + collision_rows_; ++r) g[r] = cap;
    for (; r < m; ++r) g[r] = 0.0;
    for (const auto& [slot, c] : slots_) g[velocity_rows_ + slot] = c->value + p_.options.collision_margin_m;
    for (const auto& [wp, c] : landing_) g[velocity_rows_ + collision_rows_ + wp - 1] = c->value;
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    const int dofs = p_.num_dofs();
    if (values == nullptr) {
      Index k = 0;
      int r = 0;
      for (int i = 1; i < p_.num_waypoints(); ++i) {
        for (int j = 0; j < dofs; ++j, ++r) {
          rows[k] = r;
          cols[k++] = (i - 1) * dofs + j;
          if (i > 1) {
            rows[k] = r;
            cols[k++] = (i - 2) * dofs + j;
          }
        }
      }
      for (int s = 0; s < collision_rows_; ++s, ++r) {
        const int state = s / static_cast<int>(pairs_.size());
        const int wp = state / (subs_ + 1) + 1;  // the state lies between wp - 1 and wp
        const int a = std::max(1, wp - 1);
        for (int blk : {a, wp})
          for (int j = 0; j < dofs; ++j) {
            rows[k] = r;
            cols[k++] = (blk - 1) * dofs + j;
          }
      }
      for (int step = 1; step <= landing_rows_; ++step, ++r)
        for (int j = 0; j < dofs; ++j) {
          rows[k] = r;
          cols[k++] = (p_.WaypointOf(static_cast<std::size_t>(step)) - 1) * dofs + j;
        }
      return true;
    }
    Update(x, n, new_x);
    std::fill(values, values + JacobianSize(), 0.0);
    Index k = 0;
    for (int i = 1; i < p_.num_waypoints(); ++i)
      for (int j = 0; j < dofs; ++j) {
        values[k++] = 1.0;
        if (i > 1) values[k++] = -1.0;
      }
    const Index collision_start = k;
    for (const auto& [slot, c] : slots_) {
      Number* row = values + collision_start + static_cast<Index>(slot) * 2 * dofs;
      const int state = slot / static_cast<int>(pairs_.size());
      const int wp = state / (subs_ + 1) + 1;
      const int a = std::max(1, wp - 1);
      auto add = [&](int blk, const Eigen::VectorXd& g) {
        const int offset = blk == a ? 0 : dofs;
        for (int j = 0; j < dofs; ++j) row[offset + j] += g[j];
      };
      if (c->waypoint_a >= 1) add(c->waypoint_a, c->grad_a);
      if (c->waypoint_b >= 1) add(c->waypoint_b, c->grad_b);
    }
    const Index landing_start = collision_start + static_cast<Index>(collision_rows_) * 2 * dofs;
    for (const auto& [wp, c] : landing_)
      for (int j = 0; j < dofs; ++j)
        values[landing_start + static_cast<Index>(wp - 1) * dofs + j] = c->grad_b[j];
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    *x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

 private:
  Index JacobianSize() const {
    const int dofs = p_.num_dofs();
    Index s = 0;
    for (int i = 1; i < p_.num_waypoints(); ++i) s += (i > 1 ? 2 : 1) * dofs;
    return s + static_cast<Index>(collision_rows_) * 2 * dofs + static_cast<Index>(landing_rows_) * dofs;
  }
  // One evaluation per new x; its constraints mapped to the fixed rows.
  void Update(const Number* x, Index n, bool new_x) {
    if (!new_x && have_) return;
    ev_ = Evaluate(p_, Eigen::Map<const Eigen::VectorXd>(x, n));
    have_ = true;
    slots_.clear();
    landing_.clear();
    for (const auto& c : ev_.constraints) {
      const int wp = static_cast<int>((c.key >> 38) & ((1LL << 20) - 1));
      if (c.kind == ConstraintKind::kLanding) {
        landing_[wp] = &c;
      } else if (c.kind == ConstraintKind::kCollision) {
        const int sub = static_cast<int>((c.key >> 30) & 0xff);
        const int body = static_cast<int>(((c.key >> 18) & 0xfff) - 1),
                  obstacle = static_cast<int>((c.key & 0x3ffff) - 1);
        const auto it = pairs_.find({body, obstacle});
        if (it == pairs_.end()) continue;
        const int state = (wp - 1) * (subs_ + 1) + (sub - 1);
        slots_[state * static_cast<int>(pairs_.size()) + it->second] = &c;
      }
    }
  }

  const PlanProblem& p_;
  Eigen::VectorXd* x_;
  int n_ = 0, m_ = 0, subs_ = 0, states_ = 0, velocity_rows_ = 0, collision_rows_ = 0, landing_rows_ = 0;
  std::map<std::pair<int, int>, int> pairs_;
  Evaluation ev_;
  bool have_ = false;
  std::map<int, const LinearConstraint*> slots_, landing_;
};

}  // namespace

std::unique_ptr<QpSolver> MakeIpoptQpSolver(double tolerance) {
  return std::make_unique<IpoptQpSolver>(tolerance);
}

IpoptPlanSummary SolveWithIpopt(const PlanProblem& problem, Eigen::VectorXd* x, int max_iterations,
                                double tolerance) {
  problem.Validate();
  if (x->size() != problem.num_variables())
    throw InputError("ipopt: expected a trajectory of the problem's size");
  const auto start = std::chrono::steady_clock::now();
  auto app = MakeApp(tolerance, max_iterations, true);
  Ipopt::SmartPtr<PlanNlp> nlp = new PlanNlp(problem, x);
  IpoptPlanSummary s;
  s.constraints = nlp->rows();
  s.status = StatusName(app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp))));
  s.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EvaluationRequest r;
  r.gradients = false;
  const Evaluation ev = Evaluate(problem, *x, r);
  s.cost = ev.costs.Total();
  for (const auto& c : ev.constraints) s.violation = std::max(s.violation, -c.value);
  s.violation = std::max(s.violation, std::max(0.0, ev.max_velocity_ratio - 1.0) * problem.dt());
  return s;
}

}  // namespace pourplan::planner
