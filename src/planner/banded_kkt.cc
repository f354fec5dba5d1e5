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
  single_row_.assign(static_cast<std::size_t>(ns), -1);
  for (int s = 0; s < ns; ++s) {
    if (!p_slack_x_[static_cast<std::size_t>(s)].empty()) continue;
    int with_primaries = 0, last = -1;
    for (int r : slack_rows_[static_cast<std::size_t>(s)])
      if (!rows_[static_cast<std::size_t>(r)].x.empty()) {
        ++with_primaries;
        last = r;
      }
    if (with_primaries == 1) single_row_[static_cast<std::size_t>(s)] = last;
  }
  band_.assign(static_cast<std::size_t>(np_) * (bw_ + 1), 0.0);
  column_.assign(static_cast<std::size_t>(bw_ + 1), 0.0);
  kss_.assign(static_cast<std::size_t>(ns), 0.0);
  kxs_.assign(static_cast<std::size_t>(ns), {});
  return true;
}

bool BandedKkt::Factorize(const Eigen::VectorXd& w, double reg) {
  std::fill(band_.begin(), band_.end(), 0.0);
  for (const Entry& e : p_entries_) At(e.i, e.j) += e.v;
  for (int i = 0; i < np_; ++i) At(i, i) += reg;
  const int ns = n_ - np_;
  // Rows over primaries only: w g g^T (a row's entries ascend, so b <= a below).
  auto add_outer = [this](const std::vector<std::pair<int, double>>& g, double weight) {
    for (std::size_t ia = 0; ia < g.size(); ++ia) {
      const double wa = weight * g[ia].second;
      double* row = &band_[Index(g[ia].first, 0)];  // row[j] = K(a, j) for j in the band
      for (std::size_t ib = 0; ib <= ia; ++ib) row[g[ib].first] += wa * g[ib].second;
    }
  };
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    if (row.slack < 0) add_outer(row.x, w[static_cast<Eigen::Index>(r)]);
  }
  // Each slack: its pivot k_ss and coupling k_xs, then the Schur complement k_xs k_xs^T / k_ss.
  for (int s = 0; s < ns; ++s) {
    const auto su = static_cast<std::size_t>(s);
    auto& c = kxs_[su];
    c.clear();
    const int single = single_row_[su];
    if (single >= 0) {
      // One row over primaries, g, with the slack's coefficient a and weight w, and P not
      // coupling the slack: w g g^T - (w a)^2 g g^T / k_ss = w (k_ss - w a^2) / k_ss g g^T,
      // k_ss - w a^2 summed without that row (no cancellation when it dominates k_ss).
      double rest = p_slack_diag_[su] + reg;
      for (int r : slack_rows_[su])
        if (r != single)
          rest += w[r] * rows_[static_cast<std::size_t>(r)].slack_coef *
                  rows_[static_cast<std::size_t>(r)].slack_coef;
      const Row& row = rows_[static_cast<std::size_t>(single)];
      const double wr = w[single], a = row.slack_coef;
      const double kss = rest + wr * a * a;
      if (!(kss > 0)) return false;
      kss_[su] = kss;
      for (const auto& [v, g] : row.x) c.emplace_back(v, wr * a * g);
      add_outer(row.x, wr * rest / kss);
      continue;
    }
    double kss = p_slack_diag_[su] + reg;
    // k_xs over a slack's few primaries (a row's or two): a short list, reused.
    auto add = [&c](int v, double value) {
      for (auto& [u, x] : c)
        if (u == v) {
          x += value;
          return;
        }
      c.emplace_back(v, value);
    };
    for (const auto& [v, p] : p_slack_x_[su]) add(v, p);
    for (int r : slack_rows_[su]) {
      const Row& row = rows_[static_cast<std::size_t>(r)];
      const double wr = w[r];
      kss += wr * row.slack_coef * row.slack_coef;
      for (const auto& [a, ga] : row.x) add(a, wr * row.slack_coef * ga);
      add_outer(row.x, wr);
    }
    if (!(kss > 0)) return false;
    kss_[su] = kss;
    for (const auto& [a, ka] : c)
      for (const auto& [b, kb] : c)
        if (a >= b) At(a, b) -= ka * kb / kss;
  }
  // Banded Cholesky in place, right-looking: K = L L^T, L's row i stored where K's was. After
  // column j's pivot, its entries (copied out contiguously) update the rows below it, each
  // row's window j + 1 .. i contiguous in the by-rows layout.
  std::vector<double>& col = column_;
  for (int j = 0; j < np_; ++j) {
    const double d = At(j, j);
    if (!(d > 0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d), inv = 1.0 / ljj;
    At(j, j) = ljj;
    const int m = std::min(bw_, np_ - 1 - j);
    for (int t = 1; t <= m; ++t) col[static_cast<std::size_t>(t)] = At(j + t, j) *= inv;
    for (int t = 1; t <= m; ++t) {
      const double l = col[static_cast<std::size_t>(t)];
      double* row = &band_[Index(j + t, j + 1)];  // row j + t, columns j + 1 .. j + t
      for (int k = 0; k < t; ++k) row[k] -= l * col[static_cast<std::size_t>(k + 1)];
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
  // L y' = y by rows, then L^T x = y' by columns of L^T (rows of L): both contiguous.
  for (int i = 0; i < np_; ++i) {
    const int lo = std::max(0, i - bw_);
    const double* li = &band_[Index(i, lo)];
    const double v = y[i] - Eigen::Map<const Eigen::VectorXd>(li, i - lo).dot(y.segment(lo, i - lo));
    y[i] = v / At(i, i);
  }
  for (int i = np_ - 1; i >= 0; --i) {
    y[i] /= At(i, i);
    const int lo = std::max(0, i - bw_);
    y.segment(lo, i - lo) -= y[i] * Eigen::Map<const Eigen::VectorXd>(&band_[Index(i, lo)], i - lo);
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
