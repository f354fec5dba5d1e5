// The planner's default QP backend: a primal-dual interior-point method with Mehrotra's
// predictor-corrector (S. Mehrotra, "On the implementation of a primal-dual interior point
// method", SIAM J. Optim. 2, 1992; the form of Nocedal & Wright §16.6 and of OOQP, the
// solver the paper used). Each finite side of l <= A x <= u becomes a row of G x <= h; each
// iteration factorizes P + G^T diag(z / s) G (sparse LDL^T, the pattern analysed once: the
// planner's matrix is banded over the waypoints) and solves it twice.

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "banded_kkt.h"
#include "pourplan/common/error.h"
#include "pourplan/planner/qp_solver.h"

namespace pourplan::planner {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

// The largest step in (0, 1] keeping v + a dv > 0, times the fraction to the boundary.
double StepTo(const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
  double a = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (dv[i] < 0) a = std::min(a, -v[i] / dv[i]);
  return a;
}

class InteriorPointQpSolver final : public QpSolver {
 public:
  explicit InteriorPointQpSolver(const QpOptions& options) : options_(options) { options_.Validate(); }
  std::string name() const override { return "interior_point"; }

  QpSummary Solve(const QpProblem& problem, Eigen::VectorXd* x_io, Eigen::VectorXd* y_io) override {
    const auto start = std::chrono::steady_clock::now();
    problem.Validate();
    QpSummary summary;
    const Eigen::Index n = problem.P.rows(), m = problem.A.rows();
    // G x <= h from the finite sides; `side` remembers which row of A and sign each came from.
    std::vector<Eigen::Triplet<double>> gt;
    std::vector<double> hv;
    std::vector<std::pair<Eigen::Index, double>> side;
    const Sparse At = problem.A.transpose();  // column r of At is row r of A
    for (Eigen::Index r = 0; r < m; ++r) {
      for (int sgn : {1, -1}) {
        const double bound = sgn > 0 ? problem.u[r] : -problem.l[r];
        if (!std::isfinite(bound)) continue;
        const auto row = static_cast<Eigen::Index>(hv.size());
        for (Sparse::InnerIterator it(At, static_cast<int>(r)); it; ++it)
          gt.emplace_back(static_cast<int>(row), static_cast<int>(it.row()), sgn * it.value());
        hv.push_back(bound);
        side.emplace_back(r, sgn);
      }
    }
    const auto p = static_cast<Eigen::Index>(hv.size());
    Sparse G(p, n);
    G.setFromTriplets(gt.begin(), gt.end());
    const Sparse Gt = G.transpose();
    const Eigen::VectorXd h = Eigen::Map<const Eigen::VectorXd>(hv.data(), p);
    const Eigen::VectorXd& q = problem.q;
    const Sparse& P = problem.P;

    Sparse reg(n, n);
    reg.setIdentity();
    double diag_scale = 0.0;
    for (int k = 0; k < P.outerSize(); ++k)
      for (Sparse::InnerIterator it(P, k); it; ++it)
        if (it.row() == it.col()) diag_scale = std::max(diag_scale, std::abs(it.value()));
    reg *= 1e-10 * std::max(1.0, diag_scale);
    Eigen::SimplicialLDLT<Sparse> ldlt;
    bool analysed = false;
    BandedKkt banded;
    const bool structured =
        problem.block_size > 0 &&
        banded.Init(P, G, problem.block_size, problem.num_blocks, problem.block_bandwidth);
    summary.linear_solver = structured ? "banded" : "sparse_ldlt";
    auto factorize = [&](const Eigen::VectorXd& w) {
      if (structured) return banded.Factorize(w, reg.coeff(0, 0));
      Sparse K = P + Gt * w.asDiagonal() * G + reg;
      if (!analysed) {
        ldlt.analyzePattern(K);
        analysed = true;
      }
      ldlt.factorize(K);
      return ldlt.info() == Eigen::Success;
    };
    auto solve = [&](const Eigen::VectorXd& b) -> Eigen::VectorXd {
      return structured ? banded.Solve(b) : Eigen::VectorXd(ldlt.solve(b));
    };

    // The starting point. The least-squares point of CVXOPT's QP solver (L. Vandenberghe, "The
    // CVXOPT linear and quadratic cone program solvers", 2010, §10.3): x minimises
    // 1/2 x^T P x + q^T x + 1/2 ||G x - h||^2, s = h - G x and z = -s, each shifted to be
    // positive (Mehrotra's shift, 1.5 times its most negative entry), then both moved by
    // Mehrotra's balancing terms so that no product s_i z_i starts near zero. Warm starts do
    // not help an interior-point method: the previous solution lies on the boundary. The
    // planner's rows are in metres and radians and its duals are penalties of hundreds, so
    // the start it replaces (s = max(h - G x, 1), z scaled by |q|) spent half the iterations
    // rescaling itself.
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n), s = Eigen::VectorXd::Ones(p), z = Eigen::VectorXd::Ones(p);
    if (p > 0 && factorize(Eigen::VectorXd::Ones(p))) {
      const Eigen::VectorXd x0 = solve(Gt * h - q);
      if (x0.allFinite()) {
        x = x0;
        const Eigen::VectorXd r = h - G * x;
        const double ds = std::max(0.0, -1.5 * r.minCoeff()), dz = std::max(0.0, 1.5 * r.maxCoeff());
        s = (r.array() + ds).matrix();
        z = (dz - r.array()).matrix();
        const double sz = s.dot(z);
        if (sz > 0 && s.sum() > 0 && z.sum() > 0) {
          s.array() += 0.5 * sz / z.sum();
          z.array() += 0.5 * sz / s.sum();
        }
        s = s.cwiseMax(1e-8);
        z = z.cwiseMax(1e-8);
      }
    } else if (p == 0 && x_io != nullptr && x_io->size() == n && x_io->allFinite()) {
      x = *x_io;
    }
    const double qn = q.size() ? q.lpNorm<Eigen::Infinity>() : 0.0;
    const double hn = p ? h.lpNorm<Eigen::Infinity>() : 0.0;
    summary.status = QpStatus::kIterationLimit;
    const int limit = std::min(options_.max_iterations, 200);
    for (int it = 0; it < limit; ++it) {
      summary.iterations = it + 1;
      const Eigen::VectorXd rd = P * x + q + Gt * z;
      const Eigen::VectorXd rp = G * x + s - h;
      const double mu = p ? s.dot(z) / static_cast<double>(p) : 0.0;
      summary.primal_residual = p ? rp.lpNorm<Eigen::Infinity>() : 0.0;
      summary.dual_residual = rd.lpNorm<Eigen::Infinity>();
      const double tol_p = options_.eps_abs + options_.eps_rel * std::max(1.0, hn);
      const double tol_d = options_.eps_abs + options_.eps_rel * std::max(1.0, qn);
      if (summary.primal_residual <= tol_p && summary.dual_residual <= tol_d &&
          mu <= options_.eps_abs + options_.eps_rel * std::max(1.0, std::abs(x.dot(q)))) {
        summary.status = QpStatus::kSolved;
        break;
      }
      ++summary.factorizations;
      if (!factorize(z.cwiseQuotient(s))) {
        summary.status = QpStatus::kNumericalFailure;
        break;
      }
      // Newton directions for a complementarity target r_c (s o z - target).
      auto direction = [&](const Eigen::VectorXd& rc, Eigen::VectorXd* dx, Eigen::VectorXd* ds,
                           Eigen::VectorXd* dz) {
        const Eigen::VectorXd t = (z.cwiseProduct(rp) - rc).cwiseQuotient(s);
        *dx = solve(-rd - Gt * t);
        *ds = -rp - G * *dx;
        *dz = (-rc - z.cwiseProduct(*ds)).cwiseQuotient(s);
      };
      Eigen::VectorXd dxa, dsa, dza;
      direction(s.cwiseProduct(z), &dxa, &dsa, &dza);
      const double aa = std::min(StepTo(s, dsa), StepTo(z, dza));
      const double mu_aff = p ? (s + aa * dsa).dot(z + aa * dza) / static_cast<double>(p) : 0.0;
      const double sigma = mu > 0 ? std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3) : 0.0;
      Eigen::VectorXd dx, ds, dz;
      const Eigen::VectorXd rc =
          s.cwiseProduct(z) + dsa.cwiseProduct(dza) - Eigen::VectorXd::Constant(p, sigma * mu);
      direction(rc, &dx, &ds, &dz);
      if (!dx.allFinite() || !ds.allFinite() || !dz.allFinite()) {
        summary.status = QpStatus::kNumericalFailure;
        break;
      }
      const double a = std::min(1.0, 0.99 * std::min(StepTo(s, ds), StepTo(z, dz)));
      x += a * dx;
      s += a * ds;
      z += a * dz;
      s = s.cwiseMax(1e-300);
      z = z.cwiseMax(1e-300);
    }
    if (x_io != nullptr) *x_io = x;
    if (y_io != nullptr) {
      // Multipliers per row of A: the upper side's minus the lower side's.
      *y_io = Eigen::VectorXd::Zero(m);
      for (Eigen::Index k = 0; k < p; ++k)
        (*y_io)[side[static_cast<std::size_t>(k)].first] += side[static_cast<std::size_t>(k)].second * z[k];
    }
    summary.objective = 0.5 * x.dot(P * x) + q.dot(x);
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  }

 private:
  QpOptions options_;
};

}  // namespace

std::unique_ptr<QpSolver> MakeInteriorPointQpSolver(const QpOptions& options) {
  return std::make_unique<InteriorPointQpSolver>(options);
}

std::unique_ptr<QpSolver> MakeDefaultQpSolver(const QpOptions& options) {
  return MakeInteriorPointQpSolver(options);
}

}  // namespace pourplan::planner
