#include "viscosity_solver.h"

#include <algorithm>

namespace pourplan::fluid {

ViscosityResult ViscositySolver::Apply(MacGrid& grid, double dt, double nu, bool implicit, double tolerance,
                                       int max_iterations, const int* box_lo, const int* box_hi) {
  ViscosityResult result;
  if (!(nu > 0)) return result;
  const int n[3] = {grid.nx, grid.ny, grid.nz};
  auto liquid = [&](const int c[3]) {
    for (int d = 0; d < 3; ++d) {
      if (c[d] < 0 || c[d] >= n[d]) return false;
    }
    return grid.liquid_phi[grid.CellIndex(c[0], c[1], c[2])] < 0;
  };
  auto face_in_range = [&](int a, const int f[3]) {
    for (int d = 0; d < 3; ++d) {
      if (f[d] < 0 || f[d] >= grid.FaceDim(a, d)) return false;
    }
    return true;
  };
  terms_.clear();
  rows_.clear();
  edges_.clear();
  // Diagonal strain rows, one per liquid cell and axis: e_aa = u_a(c + e_a) - u_a(c).
  const int lo[3] = {box_lo ? box_lo[0] : 0, box_lo ? box_lo[1] : 0, box_lo ? box_lo[2] : 0};
  const int up[3] = {box_hi ? box_hi[0] : n[0], box_hi ? box_hi[1] : n[1], box_hi ? box_hi[2] : n[2]};
  wet_.clear();
  for (int k = lo[2]; k < up[2]; ++k)
    for (int j = lo[1]; j < up[1]; ++j)
      for (int i = lo[0]; i < up[0]; ++i)
        if (grid.liquid_phi[grid.CellIndex(i, j, k)] < 0) wet_.push_back({i, j, k});
  for (const auto& cell : wet_) {
    const int c[3] = {cell[0], cell[1], cell[2]};
    for (int a = 0; a < 3; ++a) {
      int hi[3] = {c[0], c[1], c[2]};
      hi[a] += 1;
      rows_.push_back({2.0, static_cast<int>(terms_.size()), 2});
      terms_.push_back({a, grid.FaceIndex(a, hi[0], hi[1], hi[2]), 1.0});
      terms_.push_back({a, grid.FaceIndex(a, c[0], c[1], c[2]), -1.0});
    }
    // The twelve edges of this cell, as (pair, corner node) keys: edge of pair (a, b) at
    // corner m runs along the third axis through cell layer m_c.
    for (int pair = 0; pair < 3; ++pair) {
      const int a = pair == 2 ? 1 : 0, b = pair == 0 ? 1 : 2;
      for (int da = 0; da < 2; ++da)
        for (int db = 0; db < 2; ++db) {
          int m[3] = {c[0], c[1], c[2]};
          m[a] += da;
          m[b] += db;
          const std::uint64_t key = (static_cast<std::uint64_t>(pair) << 60) |
                                    (static_cast<std::uint64_t>(m[2]) << 40) |
                                    (static_cast<std::uint64_t>(m[1]) << 20) | static_cast<std::uint64_t>(m[0]);
          edges_.push_back(key);
        }
    }
  }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  // Shear rows: g = u_a(m) - u_a(m - e_b) + u_b(m) - u_b(m - e_a), weighted by the liquid
  // share of the four cells m, m - e_a, m - e_b, m - e_a - e_b.
  for (std::uint64_t key : edges_) {
    const int pair = static_cast<int>(key >> 60);
    const int a = pair == 2 ? 1 : 0, b = pair == 0 ? 1 : 2;
    const int m[3] = {static_cast<int>(key & 0xFFFFF), static_cast<int>((key >> 20) & 0xFFFFF),
                      static_cast<int>((key >> 40) & 0xFFFFF)};
    int wet = 0;
    for (int da = 0; da < 2; ++da)
      for (int db = 0; db < 2; ++db) {
        int c[3] = {m[0], m[1], m[2]};
        c[a] -= da;
        c[b] -= db;
        wet += liquid(c) ? 1 : 0;
      }
    int ma[3] = {m[0], m[1], m[2]}, mb[3] = {m[0], m[1], m[2]};
    ma[a] -= 1;  // m - e_a
    mb[b] -= 1;  // m - e_b
    if (!face_in_range(a, m) || !face_in_range(a, mb) || !face_in_range(b, m) || !face_in_range(b, ma)) continue;
    rows_.push_back({0.25 * wet, static_cast<int>(terms_.size()), 4});
    terms_.push_back({a, grid.FaceIndex(a, m[0], m[1], m[2]), 1.0});
    terms_.push_back({a, grid.FaceIndex(a, mb[0], mb[1], mb[2]), -1.0});
    terms_.push_back({b, grid.FaceIndex(b, m[0], m[1], m[2]), 1.0});
    terms_.push_back({b, grid.FaceIndex(b, ma[0], ma[1], ma[2]), -1.0});
  }
  // Unknowns: the open faces any row touches; closed faces keep the solid's velocity.
  for (int a = 0; a < 3; ++a) {
    if (unknown_[a].size() != grid.FaceCount(a)) unknown_[a].assign(grid.FaceCount(a), -1);
  }
  faces_.clear();
  for (const Term& t : terms_) {
    if (grid.face_weight[t.component][t.face] <= 0) continue;
    int& u = unknown_[t.component][t.face];
    if (u >= 0) continue;
    u = static_cast<int>(faces_.size());
    faces_.emplace_back(t.component, t.face);
  }
  const int size = static_cast<int>(faces_.size());
  result.unknowns = size;
  const double k = dt * nu / (grid.dx * grid.dx);
  auto value = [&](const Term& t) { return grid.face[t.component][t.face]; };
  auto is_unknown = [&](const Term& t) { return unknown_[t.component][t.face]; };
  if (size > 0 && !implicit) {
    // u -= k D^T W D u (forward Euler), closed faces at the solid's velocity.
    Eigen::VectorXd change = Eigen::VectorXd::Zero(size);
    for (const Row& r : rows_) {
      if (r.weight <= 0) continue;
      double strain = 0.0;
      for (int q = r.first; q < r.first + r.count; ++q) {
        const Term& t = terms_[static_cast<std::size_t>(q)];
        const double v = grid.face_weight[t.component][t.face] > 0 ? value(t) : grid.face_solid[t.component][t.face];
        strain += t.sign * v;
      }
      for (int q = r.first; q < r.first + r.count; ++q) {
        const Term& t = terms_[static_cast<std::size_t>(q)];
        const int u = is_unknown(t);
        if (u >= 0) change[u] -= k * r.weight * t.sign * strain;
      }
    }
    for (int u = 0; u < size; ++u) grid.face[faces_[u].first][faces_[u].second] += change[u];
  } else if (size > 0) {
    // Matrix-free conjugate gradient with a Jacobi preconditioner: A x = x + k sum_rows
    // w_r d_r (d_r . x) over the unknowns; the closed faces' part moves to the right-hand side.
    Eigen::VectorXd rhs(size), diag = Eigen::VectorXd::Ones(size);
    for (int u = 0; u < size; ++u) rhs[u] = grid.face[faces_[u].first][faces_[u].second];
    for (const Row& r : rows_) {
      if (r.weight <= 0) continue;
      const double w = k * r.weight;
      double known = 0.0;
      for (int q = r.first; q < r.first + r.count; ++q) {
        const Term& t = terms_[static_cast<std::size_t>(q)];
        const int u = is_unknown(t);
        if (u < 0) {
          known += t.sign * grid.face_solid[t.component][t.face];
        } else {
          diag[u] += w;
        }
      }
      if (known == 0.0) continue;
      for (int q = r.first; q < r.first + r.count; ++q) {
        const Term& t = terms_[static_cast<std::size_t>(q)];
        const int u = is_unknown(t);
        if (u >= 0) rhs[u] -= w * t.sign * known;
      }
    }
    auto multiply = [&](const Eigen::VectorXd& x, Eigen::VectorXd* y) {
      *y = x;
      for (const Row& r : rows_) {
        if (r.weight <= 0) continue;
        double strain = 0.0;
        for (int q = r.first; q < r.first + r.count; ++q) {
          const int u = is_unknown(terms_[static_cast<std::size_t>(q)]);
          if (u >= 0) strain += terms_[static_cast<std::size_t>(q)].sign * x[u];
        }
        if (strain == 0.0) continue;
        const double f = k * r.weight * strain;
        for (int q = r.first; q < r.first + r.count; ++q) {
          const int u = is_unknown(terms_[static_cast<std::size_t>(q)]);
          if (u >= 0) (*y)[u] += f * terms_[static_cast<std::size_t>(q)].sign;
        }
      }
    };
    // Start from u* itself (the solution for no viscosity).
    Eigen::VectorXd x(size), r(size), z(size), p(size), ap(size);
    for (int u = 0; u < size; ++u) x[u] = grid.face[faces_[u].first][faces_[u].second];
    multiply(x, &ap);
    r = rhs - ap;
    const double target = tolerance * std::max(rhs.lpNorm<Eigen::Infinity>(), 1e-30);
    result.converged = r.lpNorm<Eigen::Infinity>() <= target;
    z = r.cwiseQuotient(diag);
    p = z;
    double rz = r.dot(z);
    for (int it = 0; it < max_iterations && !result.converged; ++it) {
      multiply(p, &ap);
      const double alpha = rz / p.dot(ap);
      x += alpha * p;
      r -= alpha * ap;
      result.iterations = it + 1;
      if (r.lpNorm<Eigen::Infinity>() <= target) {
        result.converged = true;
        break;
      }
      z = r.cwiseQuotient(diag);
      const double rz_new = r.dot(z);
      p = z + (rz_new / rz) * p;
      rz = rz_new;
    }
    for (int u = 0; u < size; ++u) grid.face[faces_[u].first][faces_[u].second] = x[u];
  }
  for (const auto& [a, f] : faces_) unknown_[a][f] = -1;
  return result;
}

}  // namespace pourplan::fluid
