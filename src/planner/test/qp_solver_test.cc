// The QP backends on known problems and against each other on random QPs of the planner's
// shape (banded PSD P, joint bounds, banded velocity rows, a few collision-like rows).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>

#include "ipopt_solvers.h"
#include "pourplan/common/error.h"
#include "pourplan/planner/qp_solver.h"

namespace pourplan::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Sparse = Eigen::SparseMatrix<double>;

Sparse FromDense(const Eigen::MatrixXd& M) {
  return M.sparseView();
}

// min 1/2 (x1^2 + x2^2) - x1 - x2  s.t.  x1 + x2 <= 1, 0 <= x: x = (0.5, 0.5).
QpProblem SmallQp() {
  QpProblem p;
  p.P = FromDense(Eigen::Matrix2d::Identity());
  p.q = Eigen::Vector2d(-1, -1);
  Eigen::MatrixXd A(3, 2);
  A << 1, 1, 1, 0, 0, 1;
  p.A = FromDense(A);
  p.l = Eigen::Vector3d(-kInf, 0, 0);
  p.u = Eigen::Vector3d(1, kInf, kInf);
  return p;
}

// A random QP shaped like the planner's: `waypoints` blocks of `dofs`, P = L^T L + GN blocks.
QpProblem PlannerShapedQp(int waypoints, int dofs, int contacts, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const int n = waypoints * dofs;
  std::vector<Eigen::Triplet<double>> P;
  for (int i = 0; i < waypoints; ++i) {
    // Second differences (smoothness) and a small PSD block per waypoint (Gauss-Newton).
    for (int j = 0; j < dofs; ++j) {
      std::vector<std::pair<int, double>> st = {{i, -2.0}};
      if (i > 0) st.emplace_back(i - 1, 1.0);
      if (i + 1 < waypoints) st.emplace_back(i + 1, 1.0);
      for (auto [a, ca] : st)
        for (auto [b, cb] : st) P.emplace_back(a * dofs + j, b * dofs + j, 10.0 * ca * cb);
    }
    Eigen::VectorXd g(dofs);
    for (int j = 0; j < dofs; ++j) g[j] = normal(rng);
    const Eigen::MatrixXd B = g * g.transpose() + 1e-3 * Eigen::MatrixXd::Identity(dofs, dofs);
    for (int r = 0; r < dofs; ++r)
      for (int c = 0; c < dofs; ++c) P.emplace_back(i * dofs + r, i * dofs + c, B(r, c));
  }
  QpProblem p;
  p.P.resize(n, n);
  p.P.setFromTriplets(P.begin(), P.end());
  p.q.resize(n);
  for (int i = 0; i < n; ++i) p.q[i] = 3 * normal(rng);
  std::vector<Eigen::Triplet<double>> A;
  std::vector<double> l, u;
  int r = 0;
  for (int v = 0; v < n; ++v, ++r) {  // bounds
    A.emplace_back(r, v, 1.0);
    l.push_back(-0.5 - uni(rng));
    u.push_back(0.5 + uni(rng));
  }
  for (int i = 0; i < waypoints; ++i) {  // velocity rows
    for (int j = 0; j < dofs; ++j, ++r) {
      A.emplace_back(r, i * dofs + j, 1.0);
      if (i > 0) A.emplace_back(r, (i - 1) * dofs + j, -1.0);
      l.push_back(-0.2);
      u.push_back(0.2);
    }
  }
  for (int c = 0; c < contacts; ++c, ++r) {  // one-sided rows over two neighbouring waypoints
    const int i = static_cast<int>(uni(rng) * (waypoints - 1));
    for (int k = 0; k < 2 * dofs; ++k) A.emplace_back(r, i * dofs + k, normal(rng));
    l.push_back(-0.1 * uni(rng));
    u.push_back(kInf);
  }
  p.A.resize(r, n);
  p.A.setFromTriplets(A.begin(), A.end());
  p.l = Eigen::Map<Eigen::VectorXd>(l.data(), r);
  p.u = Eigen::Map<Eigen::VectorXd>(u.data(), r);
  return p;
}

double MaxViolation(const QpProblem& p, const Eigen::VectorXd& x) {
  const Eigen::VectorXd Ax = p.A * x;
  double v = 0.0;
  for (Eigen::Index i = 0; i < Ax.size(); ++i) v = std::max({v, p.l[i] - Ax[i], Ax[i] - p.u[i]});
  return v;
}

TEST(QpSolverTest, BothBackendsSolveTheSmallQp) {
  for (auto& solver : {MakeInteriorPointQpSolver(), MakeAdmmQpSolver()}) {
    Eigen::VectorXd x, y;
    const QpSummary s = solver->Solve(SmallQp(), &x, &y);
    EXPECT_EQ(s.status, QpStatus::kSolved) << solver->name() << ": " << s.BriefReport();
    EXPECT_NEAR(x[0], 0.5, 1e-4) << solver->name();
    EXPECT_NEAR(x[1], 0.5, 1e-4) << solver->name();
    // The constraint x1 + x2 <= 1 is active with multiplier 0.5 (P x + q + A^T y = 0).
    EXPECT_NEAR(y[0], 0.5, 1e-3) << solver->name();
  }
}

TEST(QpSolverTest, BackendsAgreeOnRandomPlannerShapedQps) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const QpProblem p = PlannerShapedQp(30, 7, 20, seed);
    Eigen::VectorXd xi, xa, y;
    QpOptions tight;
    tight.eps_abs = 1e-9;
    tight.eps_rel = 1e-9;
    tight.max_iterations = 50000;
    const QpSummary si = MakeInteriorPointQpSolver(tight)->Solve(p, &xi, &y);
    const QpSummary sa = MakeAdmmQpSolver(tight)->Solve(p, &xa, &y);
    ASSERT_EQ(si.status, QpStatus::kSolved) << si.BriefReport();
    ASSERT_EQ(sa.status, QpStatus::kSolved) << sa.BriefReport();
    EXPECT_LT(MaxViolation(p, xi), 1e-5) << seed;
    EXPECT_LT(MaxViolation(p, xa), 1e-5) << seed;
    EXPECT_NEAR(si.objective, sa.objective, 1e-5 * std::max(1.0, std::abs(si.objective))) << seed;
    EXPECT_LT((xi - xa).lpNorm<Eigen::Infinity>(), 1e-3)
        << seed << ": " << si.BriefReport() << " / " << sa.BriefReport();
  }
}

// The interior-point backend's banded path (slacks eliminated, banded Cholesky) and its
// general sparse LDL^T agree, with and without penalty slacks of the L1 form.
TEST(QpSolverTest, BandedPathMatchesTheGeneralPath) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    QpProblem p = PlannerShapedQp(25, 7, 15, seed);
    // L1 slacks for the last 15 rows: t >= 0, t + a^T x >= l.
    const int n = static_cast<int>(p.P.rows()), m = static_cast<int>(p.A.rows()), contacts = 15;
    std::vector<Eigen::Triplet<double>> A, P;
    for (int c = 0; c < p.A.outerSize(); ++c)
      for (Sparse::InnerIterator it(p.A, c); it; ++it)
        A.emplace_back(static_cast<int>(it.row()), c, it.value());
    for (int c = 0; c < p.P.outerSize(); ++c)
      for (Sparse::InnerIterator it(p.P, c); it; ++it)
        P.emplace_back(static_cast<int>(it.row()), c, it.value());
    Eigen::VectorXd q(n + contacts), l(m + contacts), u(m + contacts);
    q << p.q, Eigen::VectorXd::Constant(contacts, 5.0);
    l << p.l, Eigen::VectorXd::Zero(contacts);
    u << p.u, Eigen::VectorXd::Constant(contacts, kInf);
    for (int k = 0; k < contacts; ++k) {
      A.emplace_back(m - contacts + k, n + k, 1.0);  // the contact row gains its slack
      A.emplace_back(m + k, n + k, 1.0);             // t >= 0
    }
    QpProblem s;
    s.P.resize(n + contacts, n + contacts);
    s.P.setFromTriplets(P.begin(), P.end());
    s.q = q;
    s.A.resize(m + contacts, n + contacts);
    s.A.setFromTriplets(A.begin(), A.end());
    s.l = l;
    s.u = u;
    Eigen::VectorXd xg, xb, y;
    const QpSummary general = MakeInteriorPointQpSolver()->Solve(s, &xg, &y);
    s.block_size = 7;
    s.num_blocks = 25;
    s.block_bandwidth = 2;
    const QpSummary banded = MakeInteriorPointQpSolver()->Solve(s, &xb, &y);
    ASSERT_EQ(general.status, QpStatus::kSolved) << general.BriefReport();
    ASSERT_EQ(banded.status, QpStatus::kSolved) << banded.BriefReport();
    EXPECT_EQ(general.linear_solver, "sparse_ldlt");
    EXPECT_EQ(banded.linear_solver, "banded");
    EXPECT_EQ(general.iterations, banded.iterations) << seed;
    EXPECT_LT((xg - xb).lpNorm<Eigen::Infinity>(), 1e-6) << seed;
  }
}

TEST(QpSolverTest, UnconstrainedQpIsTheLinearSolve) {
  QpProblem p;
  Eigen::Matrix3d P;
  P << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  p.P = FromDense(P);
  p.q = Eigen::Vector3d(1, -2, 3);
  p.A.resize(0, 3);
  p.l.resize(0);
  p.u.resize(0);
  const Eigen::Vector3d exact = -P.ldlt().solve(p.q);
  for (auto& solver : {MakeInteriorPointQpSolver(), MakeAdmmQpSolver()}) {
    Eigen::VectorXd x, y;
    const QpSummary s = solver->Solve(p, &x, &y);
    EXPECT_EQ(s.status, QpStatus::kSolved) << solver->name() << ": " << s.BriefReport();
    EXPECT_LT((x - exact).norm(), 1e-4) << solver->name() << ": " << x.transpose();
  }
}

TEST(QpSolverTest, InfeasibleQpIsAStatusNotASolution) {
  QpProblem p = SmallQp();
  p.l[0] = 3.0;  // x1 + x2 >= 3 with x <= ... and x1 + x2 <= 1 on the same row: l > u is input
  EXPECT_THROW(MakeAdmmQpSolver()->Solve(p, nullptr, nullptr), InputError);
  // Rows that conflict: x1 + x2 <= 1 and x1 + x2 >= 3.
  QpProblem q = SmallQp();
  Eigen::MatrixXd A(2, 2);
  A << 1, 1, 1, 1;
  q.A = FromDense(A);
  q.l = Eigen::Vector2d(-kInf, 3.0);
  q.u = Eigen::Vector2d(1.0, kInf);
  Eigen::VectorXd x, y;
  EXPECT_EQ(MakeAdmmQpSolver()->Solve(q, &x, &y).status, QpStatus::kPrimalInfeasible);
  EXPECT_NE(MakeInteriorPointQpSolver()->Solve(q, &x, &y).status, QpStatus::kSolved);
}

TEST(QpSolverTest, BadProblemsAndOptionsAreRefusedNamingTheField) {
  QpProblem p = SmallQp();
  p.q.resize(3);
  try {
    MakeInteriorPointQpSolver()->Solve(p, nullptr, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q: expected size 2"), std::string::npos) << e.what();
  }
  QpOptions o;
  o.alpha = 2.5;
  try {
    MakeAdmmQpSolver(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pourplan::planner
