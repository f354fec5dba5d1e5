#include "../pressure_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pourplan::fluid {
namespace {

// The pressure system of an nx x ny x nz block of liquid cells with air all round (every
// missing neighbour is the free surface): diagonal 6, -1 to each neighbour that is an
// unknown, in lexicographic order as Project builds it.
PoissonSystem Block(int nx, int ny, int nz) {
  PoissonSystem a;
  a.Reset(static_cast<std::size_t>(nx * ny * nz), 6.0);
  auto row = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int r = row(i, j, k);
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                              {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (int d = 0; d < 6; ++d) {
          const int* n = nb[d];
          if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= nx || n[1] >= ny || n[2] >= nz) continue;
          a.off[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)] = -1.0;
          a.nbr[static_cast<std::size_t>(r)][static_cast<std::size_t>(d)] = row(n[0], n[1], n[2]);
        }
      }
  return a;
}

double MaxResidual(const PoissonSystem& a, const std::vector<double>& rhs, const std::vector<double>& p) {
  double worst = 0.0;
  for (int r = 0; r < a.size(); ++r) {
    const auto u = static_cast<std::size_t>(r);
    double s = a.diag[u] * p[u];
    for (int d = 0; d < 6; ++d) {
      const int c = a.nbr[u][static_cast<std::size_t>(d)];
      if (c >= 0) s += a.off[u][static_cast<std::size_t>(d)] * p[static_cast<std::size_t>(c)];
    }
    worst = std::max(worst, std::abs(s - rhs[u]));
  }
  return worst;
}

TEST(PressureSolverTest, OnePreconditionerServesTwoRightHandSidesWithTheSameArithmetic) {
  // The simulator solves the pressure and the density correction on one matrix at once
  // (docs/fluid.md, issue 17): the shared-preconditioner entry must give exactly what the
  // plain one gives, for each right-hand side.
  PoissonSystem a = Block(7, 5, 6);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> other(a.rhs.size());
  for (double& b : a.rhs) b = u(random);
  for (double& b : other) b = u(random);

  std::vector<double> plain, shared, second;
  const PcgResult r_plain = SolvePcg(a, 1e-10, 500, &plain);
  MicPreconditioner pre;
  BuildMicPreconditioner(a, &pre);
  const PcgResult r_shared = SolvePcg(a, a.rhs, pre, 1e-10, 500, &shared);
  ASSERT_TRUE(r_plain.converged);
  EXPECT_EQ(r_shared.iterations, r_plain.iterations);
  EXPECT_EQ(shared, plain);  // bit for bit
  EXPECT_LT(MaxResidual(a, a.rhs, plain), 1e-8);

  const PcgResult r_second = SolvePcg(a, other, pre, 1e-10, 500, &second);
  EXPECT_TRUE(r_second.converged);
  EXPECT_LT(MaxResidual(a, other, second), 1e-8);
  PoissonSystem b = a;
  b.rhs = other;
  std::vector<double> again;
  SolvePcg(b, 1e-10, 500, &again);
  EXPECT_EQ(second, again);

  // A zero right-hand side is solved by zero at once.
  std::vector<double> zero;
  const PcgResult r_zero = SolvePcg(a, std::vector<double>(a.rhs.size(), 0.0), pre, 1e-10, 500, &zero);
  EXPECT_TRUE(r_zero.converged);
  EXPECT_EQ(r_zero.iterations, 0);
  EXPECT_EQ(zero, std::vector<double>(a.rhs.size(), 0.0));
}

}  // namespace
}  // namespace pourplan::fluid
