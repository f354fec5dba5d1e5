#pragma once
// The pressure Poisson system over liquid cells only, in the grid's lexicographic order, and
// its MIC(0)-preconditioned conjugate gradient solve (Bridson 2015, ch. 5).

#include <array>
#include <cstddef>
#include <vector>

namespace pourplan::fluid {

struct PoissonSystem {
  // Row r: diag[r] p_r + sum over the six neighbours n of off[r][n] p_n = rhs[r]. Neighbour
  // rows are -1 where the neighbour is not an unknown. Order: -x, +x, -y, +y, -z, +z.
  std::vector<double> diag;
  std::vector<std::array<double, 6>> off;
  std::vector<std::array<int, 6>> nbr;
  std::vector<double> rhs;
  int size() const { return static_cast<int>(diag.size()); }
  /// n rows with diagonal `d`, no couplings, zero right-hand side.
  void Reset(std::size_t n, double d) {
    diag.assign(n, d);
    off.assign(n, {0, 0, 0, 0, 0, 0});
    nbr.assign(n, {-1, -1, -1, -1, -1, -1});
    rhs.assign(n, 0.0);
  }
};

struct PcgResult {
  int iterations = 0;
  double residual = 0.0;  // max norm, relative to the right-hand side's
  bool converged = false;
};

/// Solves into `p` (resized, zero start). The system must be symmetric positive (semi)definite.
PcgResult SolvePcg(const PoissonSystem& a, double tolerance, int max_iterations, std::vector<double>* p);

/// The MIC(0) preconditioner of a system: the inverse of its factor's diagonal, and each row's
/// couplings as the two sweeps take them.
struct MicPreconditioner {
  std::vector<double> inv_e;
  std::vector<std::array<double, 3>> lower, upper;
};
/// The preconditioner of `a`, for solves of the same matrix with several right-hand sides.
void BuildMicPreconditioner(const PoissonSystem& a, MicPreconditioner* m);
/// SolvePcg with the right-hand side `rhs` in place of a.rhs and the preconditioner `m` of
/// `a` (BuildMicPreconditioner): the same arithmetic, so the same result.
PcgResult SolvePcg(const PoissonSystem& a, const std::vector<double>& rhs, const MicPreconditioner& m,
                   double tolerance, int max_iterations, std::vector<double>* p);

}  // namespace pourplan::fluid
