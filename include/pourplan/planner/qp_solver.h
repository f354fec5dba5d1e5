#pragma once
/// \file
/// Convex quadratic programs of the planner's shape, behind an interface:
///
///   minimise 1/2 x^T P x + q^T x   subject to   l <= A x <= u
///
/// P symmetric positive semi-definite (n x n, sparse), A sparse (m x n); a bound that is
/// +-infinity is absent. The planner's P is banded over the waypoints (the smoothness term
/// couples a waypoint with its two neighbours on either side) and its rows of A are the
/// joint bounds, the banded velocity rows and one row per linearized collision pair.
///
/// Two backends: a primal-dual interior-point method (the default; the paper used OOQP, an
/// interior-point QP solver) and ADMM in the form of OSQP (Stellato, Banjac, Goulart, Bemporad &
/// Boyd, "OSQP: an operator splitting solver for quadratic programs", Math. Prog. Comp. 12,
/// 2020), written here because Debian packages no OSQP: each iteration solves one linear
/// system with the fixed matrix P + sigma I + A^T diag(rho) A, factorized once (sparse LDL^T,
/// Eigen's SimplicialLDLT with an AMD ordering, which keeps the band's fill-in), and the
/// step size rho adapts to the ratio of the primal and dual residuals.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>

namespace pourplan::planner {

struct QpProblem {
  Eigen::SparseMatrix<double> P;  ///< n x n, symmetric PSD (both triangles stored)
  Eigen::VectorXd q;              ///< n
  Eigen::SparseMatrix<double> A;  ///< m x n
  Eigen::VectorXd l, u;           ///< m each; l <= u, -inf / +inf for an absent bound
  /// Optional structure (the planner's): the first block_size * num_blocks unknowns are
  /// blocks that P and the rows of A couple only within `block_bandwidth` blocks of each
  /// other; every later unknown is a slack of one penalty (in P only on its diagonal and
  /// beside primaries, at most one per row). The interior-point backend then eliminates the
  /// slacks and factorizes the banded rest; without it (0), or when the structure does not
  /// hold, it uses a general sparse LDL^T.
  int block_size = 0, num_blocks = 0, block_bandwidth = 2;
  /// Throws InputError naming the field when the sizes disagree, a value is NaN or l > u.
  void Validate() const;
};

struct QpOptions {
  int max_iterations = 4000;
  double eps_abs = 1e-6;    ///< absolute tolerance on the primal and dual residuals (inf-norm)
  double eps_rel = 1e-5;    ///< relative tolerance, scaled by the residuals' terms
  double rho = 0.1;         ///< initial ADMM step; adapted every `adapt_interval` iterations
  double sigma = 1e-6;      ///< proximal regularisation of x (keeps the system definite)
  double alpha = 1.6;       ///< over-relaxation, in (0, 2)
  int adapt_interval = 25;  ///< iterations between rho updates (refactorizing when it moves 5x)
  void Validate() const;
};

enum class QpStatus {
  kSolved,            ///< both residuals within tolerance
  kIterationLimit,    ///< max_iterations reached; x is the last iterate (bounds projected)
  kPrimalInfeasible,  ///< a certificate of primal infeasibility was found
  kNumericalFailure,  ///< the factorization failed or produced non-finite values
};
const char* ToString(QpStatus status);

struct QpSummary {
  QpStatus status = QpStatus::kNumericalFailure;
  int iterations = 0;
  int factorizations = 0;
  double primal_residual = 0.0;  ///< ||A x - z||_inf
  double dual_residual = 0.0;    ///< ||P x + q + A^T y||_inf
  double objective = 0.0;        ///< 1/2 x^T P x + q^T x
  double seconds = 0.0;
  /// How the interior-point backend solved its Newton systems: "banded" (the structure
  /// hints held) or "sparse_ldlt"; ADMM: "sparse_ldlt".
  std::string linear_solver = "sparse_ldlt";
  std::string BriefReport() const;
};

class QpSolver {
 public:
  virtual ~QpSolver() = default;
  virtual std::string name() const = 0;
  /// Solves `problem`; `x` (size n) is the warm start on entry when it has the right size
  /// (ADMM; the interior-point backend starts from its own least-squares point), the
  /// solution on return; `y` (size m) the constraints' multipliers likewise.
  virtual QpSummary Solve(const QpProblem& problem, Eigen::VectorXd* x, Eigen::VectorXd* y) = 0;
};

/// The ADMM backend with `options` (validated: throws InputError naming the field).
std::unique_ptr<QpSolver> MakeAdmmQpSolver(const QpOptions& options = {});
/// The primal-dual interior-point backend (Mehrotra predictor-corrector); at most 200
/// iterations whatever max_iterations says; rho, sigma, alpha and adapt_interval unused.
std::unique_ptr<QpSolver> MakeInteriorPointQpSolver(const QpOptions& options = {});
/// The planner's default: the interior-point backend (robust where ADMM needs thousands of
/// iterations: the L1 penalty's slack rows make the QP close to a linear program).
std::unique_ptr<QpSolver> MakeDefaultQpSolver(const QpOptions& options = {});

}  // namespace pourplan::planner
