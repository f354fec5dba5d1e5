// The default QP backend: ADMM as in OSQP (Stellato et al. 2020), with Ruiz equilibration,
// per-row step sizes (equality rows stiffer, free rows soft), adaptive rho and OSQP's primal
// infeasibility certificate. One sparse LDL^T of P + sigma I + A^T diag(rho) A per rho.

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pourplan/common/error.h"
#include "pourplan/planner/qp_solver.h"

namespace pourplan::planner {

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved: return "solved";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kPrimalInfeasible: return "primal_infeasible";
    case QpStatus::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

std::string QpSummary::BriefReport() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "QP %s: %d iterations, %d factorizations, residuals %.2e / %.2e, %.2f ms",
                ToString(status), iterations, factorizations, primal_residual, dual_residual, seconds * 1e3);
  return buf;
}

void QpProblem::Validate() const {
  const auto n = P.rows();
  auto fail = [](const std::string& what) { throw InputError("QP problem: " + what); };
  if (P.cols() != n) fail("P: expected a square matrix");
  if (q.size() != n) fail("q: expected size " + std::to_string(n) + ", found " + std::to_string(q.size()));
  if (A.cols() != n) fail("A: expected " + std::to_string(n) + " columns, found " + std::to_string(A.cols()));
  if (l.size() != A.rows() || u.size() != A.rows()) fail("l, u: expected one bound per row of A");
  if (!q.allFinite()) fail("q: expected finite values");
  for (int k = 0; k < P.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, k); it; ++it)
      if (!std::isfinite(it.value())) fail("P: expected finite values");
  for (int k = 0; k < A.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
      if (!std::isfinite(it.value())) fail("A: expected finite values");
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (std::isnan(l[i]) || std::isnan(u[i]) || l[i] > u[i])
      fail("row " + std::to_string(i) + ": expected l <= u, found l = " + std::to_string(l[i]) +
           ", u = " + std::to_string(u[i]));
  }
}

void QpOptions::Validate() const {
  auto fail = [](const std::string& what) { throw InputError("QP options: " + what); };
  if (max_iterations < 1) fail("max_iterations: expected at least 1");
  if (!(eps_abs >= 0) || !(eps_rel >= 0) || eps_abs + eps_rel <= 0)
    fail("eps_abs, eps_rel: expected >= 0, not both 0");
  if (!(rho > 0) || !std::isfinite(rho)) fail("rho: expected > 0");
  if (!(sigma > 0) || !std::isfinite(sigma)) fail("sigma: expected > 0");
  if (!(alpha > 0 && alpha < 2)) fail("alpha: expected in (0, 2)");
  if (adapt_interval < 1) fail("adapt_interval: expected at least 1");
}

namespace {

using Sparse = Eigen::SparseMatrix<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRhoMin = 1e-6, kRhoMax = 1e6, kEqualityScale = 1e3;

double InfNorm(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>();
}

// Column inf-norms of a sparse matrix.
Eigen::VectorXd ColumnNorms(const Sparse& M) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(M.cols());
  for (int k = 0; k < M.outerSize(); ++k)
    for (Sparse::InnerIterator it(M, k); it; ++it) c[it.col()] = std::max(c[it.col()], std::abs(it.value()));
  return c;
}
Eigen::VectorXd RowNorms(const Sparse& M) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(M.rows());
  for (int k = 0; k < M.outerSize(); ++k)
    for (Sparse::InnerIterator it(M, k); it; ++it) r[it.row()] = std::max(r[it.row()], std::abs(it.value()));
  return r;
}
Eigen::VectorXd SafeInverseSqrt(const Eigen::VectorXd& v) {
  Eigen::VectorXd s(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) s[i] = v[i] < 1e-4 ? 1.0 : 1.0 / std::sqrt(std::min(v[i], 1e4));
  return s;
}

class AdmmQpSolver final : public QpSolver {
 public:
  explicit AdmmQpSolver(const QpOptions& options) : options_(options) { options_.Validate(); }
  std::string name() const override { return "admm"; }

  QpSummary Solve(const QpProblem& problem, Eigen::VectorXd* x_io, Eigen::VectorXd* y_io) override {
    const auto start = std::chrono::steady_clock::now();
    problem.Validate();
    QpSummary summary;
    const Eigen::Index n = problem.P.rows(), m = problem.A.rows();

    // Ruiz equilibration: D scales the variables, E the rows, c the cost.
    Eigen::VectorXd D = Eigen::VectorXd::Ones(n), E = Eigen::VectorXd::Ones(m);
    Sparse P = problem.P, A = problem.A;
    Eigen::VectorXd q = problem.q;
    for (int pass = 0; pass < 10; ++pass) {
      Eigen::VectorXd col = ColumnNorms(P);
      if (m > 0) col = col.cwiseMax(ColumnNorms(A));
      const Eigen::VectorXd d = SafeInverseSqrt(col);
      Eigen::VectorXd e = m > 0 ? SafeInverseSqrt(RowNorms(A)) : Eigen::VectorXd();
      P = d.asDiagonal() * P * d.asDiagonal();
      q = d.asDiagonal() * q;
      if (m > 0) A = e.asDiagonal() * A * d.asDiagonal();
      D = D.cwiseProduct(d);
      if (m > 0) E = E.cwiseProduct(e);
    }
    double c = 1.0;
    {
      const Eigen::VectorXd col = ColumnNorms(P);
      const double mean = n > 0 ? col.mean() : 0.0;
      const double scale = std::max(mean, InfNorm(q));
      if (scale > 1e-4) c = 1.0 / std::min(scale, 1e4);
      P *= c;
      q *= c;
    }
    Eigen::VectorXd l(m), u(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      l[i] = std::isfinite(problem.l[i]) ? E[i] * problem.l[i] : -kInf;
      u[i] = std::isfinite(problem.u[i]) ? E[i] * problem.u[i] : kInf;
    }
    const Sparse At = A.transpose();

    // Warm start (in scaled units).
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n), y = Eigen::VectorXd::Zero(m);
    if (x_io != nullptr && x_io->size() == n && x_io->allFinite()) x = x_io->cwiseQuotient(D);
    if (y_io != nullptr && y_io->size() == m && y_io->allFinite())
      y = (E.cwiseInverse().asDiagonal() * *y_io) * c;
    Eigen::VectorXd z = (A * x).cwiseMax(l).cwiseMin(u);

    double rho = options_.rho;
    Eigen::VectorXd rho_vec(m);
    auto set_rho = [&](double r) {
      rho = std::clamp(r, kRhoMin, kRhoMax);
      for (Eigen::Index i = 0; i < m; ++i) {
        if (!std::isfinite(l[i]) && !std::isfinite(u[i])) {
          rho_vec[i] = kRhoMin;
        } else if (u[i] - l[i] < 1e-12) {
          rho_vec[i] = kEqualityScale * rho;
        } else {
          rho_vec[i] = rho;
        }
      }
    };
    Eigen::SimplicialLDLT<Sparse> ldlt;
    bool analyzed = false;
    Sparse identity(n, n);
    identity.setIdentity();
    auto factorize = [&]() -> bool {
      Sparse K = P + options_.sigma * identity;
      if (m > 0) K += At * rho_vec.asDiagonal() * A;
      if (!analyzed) {
        ldlt.analyzePattern(K);
        analyzed = true;
      }
      ldlt.factorize(K);
      ++summary.factorizations;
      return ldlt.info() == Eigen::Success;
    };
    set_rho(rho);
    if (!factorize()) {
      summary.status = QpStatus::kNumericalFailure;
      return Finish(summary, start, problem, x, y, D, E, c, x_io, y_io);
    }

    const double alpha = options_.alpha, sigma = options_.sigma;
    Eigen::VectorXd x_tilde(n), z_tilde(m), z_prev(m), y_prev(m), rhs(n);
    Eigen::VectorXd Ax(m), Px(n), Aty(n);
    const Eigen::VectorXd Dinv = D.cwiseInverse(), Einv = E.cwiseInverse();
    summary.status = QpStatus::kIterationLimit;
    for (int it = 1; it <= options_.max_iterations; ++it) {
      summary.iterations = it;
      rhs = sigma * x - q;
      if (m > 0) rhs += At * (rho_vec.cwiseProduct(z) - y);
      x_tilde = ldlt.solve(rhs);
      if (!x_tilde.allFinite()) {
        summary.status = QpStatus::kNumericalFailure;
        break;
      }
      z_tilde = A * x_tilde;
      x = alpha * x_tilde + (1 - alpha) * x;
      z_prev = z;
      y_prev = y;
      const Eigen::VectorXd relaxed = alpha * z_tilde + (1 - alpha) * z_prev;
      z = (relaxed + y.cwiseQuotient(rho_vec)).cwiseMax(l).cwiseMin(u);
      y += rho_vec.cwiseProduct(relaxed - z);

      // Residuals in the problem's own units.
      Ax = A * x;
      Px = P * x;
      Aty = At * y;
      const double prim = m > 0 ? InfNorm(Einv.cwiseProduct(Ax - z)) : 0.0;
      const double dual = InfNorm(Dinv.cwiseProduct(Px + q + Aty)) / c;
      const double prim_scale =
          m > 0 ? std::max(InfNorm(Einv.cwiseProduct(Ax)), InfNorm(Einv.cwiseProduct(z))) : 0.0;
      const double dual_scale = std::max({InfNorm(Dinv.cwiseProduct(Px)), InfNorm(Dinv.cwiseProduct(Aty)),
                                          InfNorm(Dinv.cwiseProduct(q))}) /
                                c;
      summary.primal_residual = prim;
      summary.dual_residual = dual;
      if (prim <= options_.eps_abs + options_.eps_rel * prim_scale &&
          dual <= options_.eps_abs + options_.eps_rel * dual_scale) {
        summary.status = QpStatus::kSolved;
        break;
      }
      // Primal infeasibility (OSQP §3.4): dy with A^T dy ~ 0 and u^T dy+ + l^T dy- < 0.
      if (m > 0 && it % 10 == 0) {
        const Eigen::VectorXd dy = y - y_prev;
        const double dy_norm = InfNorm(Einv.asDiagonal() * dy);
        if (dy_norm > 1e-12) {
          const double at_dy = InfNorm(Dinv.asDiagonal() * (At * dy));
          double support = 0.0;
          bool finite = true;
          for (Eigen::Index i = 0; i < m; ++i) {
            if (dy[i] > 0) {
              if (!std::isfinite(u[i]))
                finite = false;
              else
                support += u[i] * dy[i];
            } else if (dy[i] < 0) {
              if (!std::isfinite(l[i]))
                finite = false;
              else
                support += l[i] * dy[i];
            }
          }
          if (finite && at_dy <= 1e-6 * dy_norm && support <= -1e-6 * dy_norm) {
            summary.status = QpStatus::kPrimalInfeasible;
            break;
          }
        }
      }
      if (it % options_.adapt_interval == 0) {
        const double pn = prim / std::max(prim_scale, 1e-12);
        const double dn = dual / std::max(dual_scale, 1e-12);
        const double next = rho * std::sqrt(pn / std::max(dn, 1e-12));
        if (next > 5 * rho || next < rho / 5) {
          set_rho(next);
          if (!factorize()) {
            summary.status = QpStatus::kNumericalFailure;
            break;
          }
        }
      }
    }
    return Finish(summary, start, problem, x, y, D, E, c, x_io, y_io);
  }

 private:
  static QpSummary Finish(QpSummary& summary, std::chrono::steady_clock::time_point start,
                          const QpProblem& problem, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                          const Eigen::VectorXd& D, const Eigen::VectorXd& E, double c, Eigen::VectorXd* x_io,
                          Eigen::VectorXd* y_io) {
    const Eigen::VectorXd xs = D.cwiseProduct(x);
    if (x_io != nullptr) *x_io = xs;
    if (y_io != nullptr) *y_io = E.cwiseProduct(y) / c;
    summary.objective = 0.5 * xs.dot(problem.P * xs) + problem.q.dot(xs);
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  }

  QpOptions options_;
};

}  // namespace

std::unique_ptr<QpSolver> MakeAdmmQpSolver(const QpOptions& options) {
  return std::make_unique<AdmmQpSolver>(options);
}

}  // namespace pourplan::planner
