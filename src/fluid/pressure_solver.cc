#include "pressure_solver.h"

#include <algorithm>
#include <cmath>

namespace pourplan::fluid {
namespace {

double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

void Multiply(const PoissonSystem& a, const std::vector<double>& x, std::vector<double>* y) {
  const int n = a.size();
  for (int r = 0; r < n; ++r) {
    double s = a.diag[static_cast<std::size_t>(r)] * x[static_cast<std::size_t>(r)];
    for (int d = 0; d < 6; ++d) {
      const int c = a.nbr[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)];
      if (c >= 0)
        s += a.off[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)] * x[static_cast<std::size_t>(c)];
    }
    (*y)[static_cast<std::size_t>(r)] = s;
  }
}

// Modified incomplete Cholesky, level zero: L = F E^-1 + E with E diagonal (stored as its
// inverse), tuned towards MIC by tau and guarded against small pivots.
void BuildPreconditioner(const PoissonSystem& a, std::vector<double>* inv_e) {
  constexpr double kTau = 0.97, kSigma = 0.25;
  const int n = a.size();
  inv_e->assign(static_cast<std::size_t>(n), 0.0);
  for (int r = 0; r < n; ++r) {
    const auto& nb = a.nbr[static_cast<std::size_t>(r)];
    double e = a.diag[static_cast<std::size_t>(r)];
    // Lower neighbours: -x, -y, -z (even slots). Their +x/+y/+z couplings to r are off[lower][slot+1].
    for (int d = 0; d < 6; d += 2) {
      const int l = nb[static_cast<std::size_t>(d)];
      if (l < 0) continue;
      const auto& lo = a.off[static_cast<std::size_t>(l)];
      const double il = (*inv_e)[static_cast<std::size_t>(l)];
      const double c = lo[static_cast<std::size_t>(d + 1)];  // coupling lower -> r
      double other = 0.0;                                    // the lower row's other upper couplings
      for (int d2 = 1; d2 < 6; d2 += 2) {
        if (d2 != d + 1 && a.nbr[static_cast<std::size_t>(l)][static_cast<std::size_t>(d2)] >= 0)
          other += lo[static_cast<std::size_t>(d2)];
      }
      e -= c * c * il * il + kTau * c * other * il * il;
    }
    if (e < kSigma * a.diag[static_cast<std::size_t>(r)]) e = a.diag[static_cast<std::size_t>(r)];
    (*inv_e)[static_cast<std::size_t>(r)] = e > 0 ? 1.0 / std::sqrt(e) : 0.0;
  }
}

// The factor's couplings, each premultiplied by its pivot as the sweeps use them: a row's
// lower neighbours l (-x, -y, -z) enter the forward sweep as off[l][to row] inv_e[l], its upper
// ones (+x, +y, +z) the backward sweep as off[row][to u] inv_e[row]. The same products as the
// sweeps took them, so the same results, with each row's numbers side by side.
void BuildSweepCoefficients(const PoissonSystem& a, MicPreconditioner* m) {
  const int n = a.size();
  m->lower.resize(static_cast<std::size_t>(n));
  m->upper.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    const auto& nb = a.nbr[static_cast<std::size_t>(r)];
    for (int h = 0; h < 3; ++h) {
      const int l = nb[static_cast<std::size_t>(2 * h)];
      m->lower[static_cast<std::size_t>(r)][static_cast<std::size_t>(h)] =
          l >= 0 ? a.off[static_cast<std::size_t>(l)][static_cast<std::size_t>(2 * h + 1)] *
                       m->inv_e[static_cast<std::size_t>(l)]
                 : 0.0;
      m->upper[static_cast<std::size_t>(r)][static_cast<std::size_t>(h)] =
          a.off[static_cast<std::size_t>(r)][static_cast<std::size_t>(2 * h + 1)] *
          m->inv_e[static_cast<std::size_t>(r)];
    }
  }
}

void ApplyPreconditioner(const PoissonSystem& a, const MicPreconditioner& m, const std::vector<double>& r,
                         std::vector<double>* z, std::vector<double>* q) {
  const int n = a.size();
  const std::vector<double>& inv_e = m.inv_e;
  // Solve L q = r (forward).
  for (int i = 0; i < n; ++i) {
    double t = r[static_cast<std::size_t>(i)];
    const auto& nb = a.nbr[static_cast<std::size_t>(i)];
    const auto& lower = m.lower[static_cast<std::size_t>(i)];
    for (int h = 0; h < 3; ++h) {
      const int l = nb[static_cast<std::size_t>(2 * h)];
      if (l >= 0) t -= lower[static_cast<std::size_t>(h)] * (*q)[static_cast<std::size_t>(l)];
    }
    (*q)[static_cast<std::size_t>(i)] = t * inv_e[static_cast<std::size_t>(i)];
  }
  // Solve L^T z = q (backward).
  for (int i = n - 1; i >= 0; --i) {
    double t = (*q)[static_cast<std::size_t>(i)];
    const auto& nb = a.nbr[static_cast<std::size_t>(i)];
    const auto& upper = m.upper[static_cast<std::size_t>(i)];
    for (int h = 0; h < 3; ++h) {
      const int u = nb[static_cast<std::size_t>(2 * h + 1)];
      if (u >= 0) t -= upper[static_cast<std::size_t>(h)] * (*z)[static_cast<std::size_t>(u)];
    }
    (*z)[static_cast<std::size_t>(i)] = t * inv_e[static_cast<std::size_t>(i)];
  }
}

}  // namespace

void BuildMicPreconditioner(const PoissonSystem& a, MicPreconditioner* m) {
  BuildPreconditioner(a, &m->inv_e);
  BuildSweepCoefficients(a, m);
}

PcgResult SolvePcg(const PoissonSystem& a, double tolerance, int max_iterations, std::vector<double>* p) {
  MicPreconditioner m;
  if (a.size() > 0) BuildMicPreconditioner(a, &m);
  return SolvePcg(a, a.rhs, m, tolerance, max_iterations, p);
}

PcgResult SolvePcg(const PoissonSystem& a, const std::vector<double>& rhs, const MicPreconditioner& pre,
                   double tolerance, int max_iterations, std::vector<double>* p) {
  const std::size_t n = static_cast<std::size_t>(a.size());
  p->assign(n, 0.0);
  PcgResult result;
  if (n == 0) {
    result.converged = true;
    return result;
  }
  std::vector<double> r = rhs, z(n), q(n), s(n), as(n);
  const double norm_b = MaxAbs(r);
  if (norm_b == 0.0) {
    result.converged = true;
    return result;
  }
  ApplyPreconditioner(a, pre, r, &z, &q);
  s = z;
  double rho = Dot(z, r);
  for (int it = 1; it <= max_iterations; ++it) {
    Multiply(a, s, &as);
    const double alpha = rho / Dot(s, as);
    for (std::size_t i = 0; i < n; ++i) {
      (*p)[i] += alpha * s[i];
      r[i] -= alpha * as[i];
    }
    result.iterations = it;
    result.residual = MaxAbs(r) / norm_b;
    if (result.residual <= tolerance) {
      result.converged = true;
      return result;
    }
    ApplyPreconditioner(a, pre, r, &z, &q);
    const double rho_new = Dot(z, r);
    const double beta = rho_new / rho;
    rho = rho_new;
    for (std::size_t i = 0; i < n; ++i) s[i] = z[i] + beta * s[i];
  }
  return result;
}

}  // namespace pourplan::fluid
