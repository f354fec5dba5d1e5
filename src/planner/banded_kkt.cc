#include "banded_kkt.h"

#include <algorithm>
#include <cmath>

namespace pourplan::planner {

using Sparse = Eigen::SparseMatrix<double>;

bool BandedKkt::Init(const Sparse& P, const Sparse& G, int block_size, int num_blocks, int bandwidth) {
  if (block_size <= 0 || num_blocks <= 0 || bandwidth < 0) return false;
  n_ = static_cast<int>(P.rows());
  np_ = block_size * num_blocks;
  if (np_ > n_) return false;
  bw_ = std::min(np_ - 1, (bandwidth + 1) * block_size - 1);
  const int ns = n_ - np_;
  auto block = [&](int v) { return v / block_size; };
  p_entries_.clear();
  p_slack_diag_.assign(static_cast<std::size_t>(ns), 0.0);
  p_slack_x_.assign(static_cast<std::size_t>(ns), {});
  for (int c = 0; c < P.outerSize(); ++c) {
    for (Sparse::InnerIterator it(P, c); it; ++it) {
      const int i = static_cast<int>(it.row()), j = static_cast<int>(it.col());
      if (i < np_ && j < np_) {
        if (std::abs(block(i) - block(j)) > bandwidth || i - j > bw_ || j - i > bw_) return false;
        if (i >= j) p_entries_.push_back({i, j, it.value()});
      } else if (i >= np_ && j >= np_) {
        if (i != j) return false;  // slacks couple only through primaries
        p_slack_diag_[static_cast<std::size_t>(i - np_)] += it.value();
      } else if (i >= np_) {
        p_slack_x_[static_cast<std::size_t>(i - np_)].emplace_back(j, it.value());
      }
    }
  }
  const Sparse Gr = G;  // column-major: gather rows
  rows_.assign(static_cast<std::size_t>(G.rows()), Row{});
  for (int c = 0; c < Gr.outerSize(); ++c) {
    for (Sparse::InnerIterator it(Gr, c); it; ++it) {
      Row& r = rows_[static_cast<std::size_t>(it.row())];
      if (c >= np_) {
        if (r.slack >= 0) return false;  // two slacks in one row
        r.slack = c - np_;
        r.slack_coef = it.value();
      } else {
        r.x.emplace_back(c, it.value());
      }
    }
  }
  slack_rows_.assign(static_cast<std::size_t>(ns), {});
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    // Every pair of primaries a row or a slack couples must lie within the band.
    int lo = np_, hi = -1;
    for (const auto& [v, g] : row.x) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (row.slack >= 0) {
      slack_rows_[static_cast<std::size_t>(row.slack)].push_back(static_cast<int>(r));
      for (const auto& [v, g] : p_slack_x_[static_cast<std::size_t>(row.slack)]) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (hi >= 0 && hi - lo > bw_) return false;
  }
  for (int s = 0; s < ns; ++s) {
    if (slack_rows_[static_cast<std::size_t>(s)].empty() && p_slack_diag_[static_cast<std::size_t>(s)] <= 0)
      return false;  // a free slack with no curvature: leave it to the general solver
    int lo = np_, hi = -1;
    for (int r : slack_rows_[static_cast<std::size_t>(s)])
      for (const auto& [v, g] : rows_[static_cast<std::size_t>(r)].x) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    for (const auto& [v, g] : p_slack_x_[static_cast<std::size_t>(s)]) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi >= 0 && hi - lo > bw_) return false;
  }
  band_.assign(static_cast<std::size_t>(np_) * (bw_ + 1), 0.0);
  kss_.assign(static_cast<std::size_t>(ns), 0.0);
  kxs_.assign(static_cast<std::size_t>(ns), {});
  return true;
}

bool BandedKkt::Factorize(const Eigen::VectorXd& w, double reg) {
  std::fill(band_.begin(), band_.end(), 0.0);
  for (const Entry& e : p_entries_) At(e.i, e.j) += e.v;
  for (int i = 0; i < np_; ++i) At(i, i) += reg;
  const int ns = n_ - np_;
  // Rows over primaries only: w g g^T.
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    if (row.slack >= 0) continue;
    const double wr = w[static_cast<Eigen::Index>(r)];
    for (const auto& [a, ga] : row.x)
      for (const auto& [b, gb] : row.x)
        if (a >= b) At(a, b) += wr * ga * gb;
  }
  // Each slack: its pivot k_ss and coupling k_xs, then the Schur complement k_xs k_xs^T / k_ss.
  for (int s = 0; s < ns; ++s) {
    double kss = p_slack_diag_[static_cast<std::size_t>(s)] + reg;
    // k_xs over a slack's few primaries (a row's or two): a short list, reused.
    auto& c = kxs_[static_cast<std::size_t>(s)];
    c.clear();
    auto add = [&c](int v, double value) {
      for (auto& [u, x] : c)
        if (u == v) {
          x += value;
          return;
        }
      c.emplace_back(v, value);
    };
    for (const auto& [v, p] : p_slack_x_[static_cast<std::size_t>(s)]) add(v, p);
    for (int r : slack_rows_[static_cast<std::size_t>(s)]) {
      const Row& row = rows_[static_cast<std::size_t>(r)];
      const double wr = w[r];
      kss += wr * row.slack_coef * row.slack_coef;
      for (const auto& [a, ga] : row.x) add(a, wr * row.slack_coef * ga);
      for (const auto& [a, ga] : row.x)
        for (const auto& [b, gb] : row.x)
          if (a >= b) At(a, b) += wr * ga * gb;
    }
    if (!(kss > 0)) return false;
    kss_[static_cast<std::size_t>(s)] = kss;
    for (const auto& [a, ka] : c)
      for (const auto& [b, kb] : c)
        if (a >= b) At(a, b) -= ka * kb / kss;
  }
  // Banded Cholesky in place: K = L L^T, L's column j stored where K's was.
  for (int j = 0; j < np_; ++j) {
    double d = At(j, j);
    const int k0 = std::max(0, j - bw_);
    for (int k = k0; k < j; ++k) d -= At(j, k) * At(j, k);
    if (!(d > 0) || !std::isfinite(d)) return false;
    d = std::sqrt(d);
    At(j, j) = d;
    const int i1 = std::min(np_ - 1, j + bw_);
    for (int i = j + 1; i <= i1; ++i) {
      double v = At(i, j);
      const int kk = std::max(k0, i - bw_);
      for (int k = kk; k < j; ++k) v -= At(i, k) * At(j, k);
      At(i, j) = v / d;
    }
  }
  return true;
}

Eigen::VectorXd BandedKkt::Solve(const Eigen::VectorXd& b) const {
  const int ns = n_ - np_;
  // Reduce: b_x - K_xs K_ss^-1 b_s.
  Eigen::VectorXd y = b.head(np_);
  for (int s = 0; s < ns; ++s) {
    const double f = b[np_ + s] / kss_[static_cast<std::size_t>(s)];
    for (const auto& [a, ka] : kxs_[static_cast<std::size_t>(s)]) y[a] -= ka * f;
  }
  // L y' = y, then L^T x = y'.
  for (int i = 0; i < np_; ++i) {
    double v = y[i];
    for (int k = std::max(0, i - bw_); k < i; ++k) v -= At(i, k) * y[k];
    y[i] = v / At(i, i);
  }
  for (int i = np_ - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k <= std::min(np_ - 1, i + bw_); ++k) v -= At(k, i) * y[k];
    y[i] = v / At(i, i);
  }
  Eigen::VectorXd x(n_);
  x.head(np_) = y;
  for (int s = 0; s < ns; ++s) {
    double v = b[np_ + s];
    for (const auto& [a, ka] : kxs_[static_cast<std::size_t>(s)]) v -= ka * y[a];
    x[np_ + s] = v / kss_[static_cast<std::size_t>(s)];
  }
  return x;
}

}  // namespace pourplan::planner
