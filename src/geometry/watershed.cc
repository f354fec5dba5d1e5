#include "watershed.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "circular_segment.h"
#include "pourplan/common/error.h"

namespace pourplan::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// 5-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr double kGaussX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                               0.9061798459386640};
constexpr double kGaussW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                               0.2369268850561891};

// Fraction of a cell's area below a level, when the height over the cell is h_min + p u + q v
// for u, v uniform in [0, 1]: the distribution function of a sum of two uniform variables.
double BelowFraction(double t, double p, double q) {
  if (t <= 0.0) return 0.0;
  if (t >= p + q) return 1.0;
  if (p > q) std::swap(p, q);
  if (p <= 1e-12 * q) return t / q;
  if (t < p) return t * t / (2.0 * p * q);
  if (t < q) return (t - 0.5 * p) / q;
  const double u = p + q - t;
  return 1.0 - u * u / (2.0 * p * q);
}

// The z range within [z0, z1] where r(z) >= c (hull of the pieces; r is piecewise linear).
void InsideZRange(const Container& container, double z0, double z1, double c, double* lo, double* hi) {
  std::vector<double> knots = {z0};
  for (const auto& q : container.spec().profile) {
    if (q.y() > z0 && q.y() < z1) knots.push_back(q.y());
  }
  knots.push_back(z1);
  *lo = kInf;
  *hi = -kInf;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double za = knots[k], zb = knots[k + 1];
    const double ra = container.RadiusAt(za) - c, rb = container.RadiusAt(zb) - c;
    if (ra < 0 && rb < 0) continue;
    double a = za, b = zb;
    if (ra < 0) a = za + (zb - za) * ra / (ra - rb);
    if (rb < 0) b = za + (zb - za) * ra / (ra - rb);
    *lo = std::min(*lo, a);
    *hi = std::max(*hi, b);
  }
}

}  // namespace

SliceGrid BuildSliceGrid(const Container& container, int cells) {
  POURPLAN_DEMAND(cells >= 4);
  SliceGrid g;
  const double rmax = container.max_inner_radius();
  const double height = container.height();
  const double s = std::max(2.0 * rmax, height) / cells;
  g.nx = std::max(2, static_cast<int>(std::lround(2.0 * rmax / s)));
  g.nz = std::max(2, static_cast<int>(std::lround(height / s)));
  g.x0 = -rmax;
  g.sx = 2.0 * rmax / g.nx;
  g.sz = height / g.nz;
  g.lip_radius = container.lip_radius();
  g.height = height;
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.nz;
  g.weight.assign(n, 0.0);
  g.vedge_lo.assign(n, kInf);
  g.vedge_hi.assign(n, -kInf);
  g.hedge_lo.assign(n, kInf);
  g.hedge_hi.assign(n, -kInf);

  std::vector<double> chord_at_edge(g.nx + 1);
  for (int iz = 0; iz < g.nz; ++iz) {
    const double z0 = iz * g.sz, z1 = (iz + 1) * g.sz;
    // Split the row at profile corners so the quadrature sees a smooth r(z) on each piece.
    std::vector<double> knots = {z0};
    for (const auto& q : container.spec().profile) {
      if (q.y() > z0 && q.y() < z1) knots.push_back(q.y());
    }
    knots.push_back(z1);
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      const double half = 0.5 * (knots[k + 1] - knots[k]);
      const double mid = 0.5 * (knots[k + 1] + knots[k]);
      for (int qi = 0; qi < 5; ++qi) {
        const double r = container.RadiusAt(mid + half * kGaussX[qi]);
        for (int ix = 0; ix <= g.nx; ++ix) chord_at_edge[ix] = ChordIntegral(r, g.x0 + ix * g.sx);
        for (int ix = 0; ix < g.nx; ++ix) {
          g.weight[g.Index(ix, iz)] += half * kGaussW[qi] * (chord_at_edge[ix + 1] - chord_at_edge[ix]);
        }
      }
    }
    // Shared edges, clipped to B.
    for (int ix = 0; ix < g.nx; ++ix) {
      const int c = g.Index(ix, iz);
      if (ix > 0) InsideZRange(container, z0, z1, std::abs(g.x0 + ix * g.sx), &g.vedge_lo[c], &g.vedge_hi[c]);
      if (iz > 0) {
        const double r = container.RadiusAt(z0);
        g.hedge_lo[c] = std::max(g.x0 + ix * g.sx, -r);
        g.hedge_hi[c] = std::min(g.x0 + (ix + 1) * g.sx, r);
      }
    }
  }
  double total = 0.0;
  for (double w : g.weight) total += w;
  // Scale so the cells add up to |B| exactly (the quadrature error is ~1e-6 relative).
  const double scale = container.bounding_volume() / total;
  for (double& w : g.weight) w *= scale;
  g.total_weight = container.bounding_volume();
  g.quadrature_total = total;
  return g;
}

double LevelCurve::LevelForVolume(double vol) const {
  POURPLAN_DEMAND(volume.size() >= 2);
  const auto it = std::upper_bound(volume.begin(), volume.end(), vol);
  if (it == volume.end()) return level_lo + (volume.size() - 1) * level_step;
  const auto k = static_cast<std::size_t>(it - volume.begin());
  if (k == 0) return level_lo;
  const double v0 = volume[k - 1], v1 = volume[k];
  const double f = v1 > v0 ? (vol - v0) / (v1 - v0) : 1.0;
  return level_lo + (static_cast<double>(k - 1) + f) * level_step;
}

LevelCurve FloodAtTilt(const SliceGrid& g, double theta, int levels) {
  POURPLAN_DEMAND(levels >= 2);
  const double st = std::max(0.0, std::sin(theta));
  const double ct = std::cos(theta);
  const std::size_t n = g.weight.size();
  auto hmin_of = [&](int ix, int iz) {
    return -(g.x0 + (ix + 1) * g.sx) * st + (ct >= 0 ? iz * g.sz : (iz + 1) * g.sz) * ct;
  };
  const double p_extent = st * g.sx, q_extent = std::abs(ct) * g.sz;

  // Source: the inside cell with the lowest corner.
  int source = -1;
  double source_level = kInf;
  double level_lo = kInf, level_hi = -kInf;
  for (int iz = 0; iz < g.nz; ++iz) {
    for (int ix = 0; ix < g.nx; ++ix) {
      if (g.weight[g.Index(ix, iz)] <= 0.0) continue;
      const double h = hmin_of(ix, iz);
      level_lo = std::min(level_lo, h);
      level_hi = std::max(level_hi, h + p_extent + q_extent);
      if (h < source_level) {
        source_level = h;
        source = g.Index(ix, iz);
      }
    }
  }
  POURPLAN_DEMAND(source >= 0);

  // Priority flood: best[c] is the lowest level at which water reaches cell c.
  std::vector<double> best(n, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  best[source] = source_level;
  queue.emplace(source_level, source);
  auto relax = [&](int to, double level) {
    if (g.weight[to] > 0.0 && level < best[to]) {
      best[to] = level;
      queue.emplace(level, to);
    }
  };
  while (!queue.empty()) {
    const auto [level, c] = queue.top();
    queue.pop();
    if (level > best[c]) continue;
    const int ix = c % g.nx, iz = c / g.nx;
    auto vedge_min = [&](int cell, int edge_ix) {
      const double x = g.x0 + edge_ix * g.sx;
      return -x * st + std::min(g.vedge_lo[cell] * ct, g.vedge_hi[cell] * ct);
    };
    auto hedge_min = [&](int cell, int edge_iz) { return edge_iz * g.sz * ct - g.hedge_hi[cell] * st; };
    if (ix + 1 < g.nx) {
      const int to = g.Index(ix + 1, iz);
      if (g.vedge_lo[to] <= g.vedge_hi[to]) relax(to, std::max(level, vedge_min(to, ix + 1)));
    }
    if (ix > 0 && g.vedge_lo[c] <= g.vedge_hi[c]) {
      relax(g.Index(ix - 1, iz), std::max(level, vedge_min(c, ix)));
    }
    if (iz + 1 < g.nz) {
      const int to = g.Index(ix, iz + 1);
      if (g.hedge_lo[to] <= g.hedge_hi[to]) relax(to, std::max(level, hedge_min(to, iz + 1)));
    }
    if (iz > 0 && g.hedge_lo[c] <= g.hedge_hi[c]) {
      relax(g.Index(ix, iz - 1), std::max(level, hedge_min(c, iz)));
    }
  }

  LevelCurve curve;
  curve.lip_level = g.height * ct - g.lip_radius * st;
  // The opening: the top edges of the top row, clipped to the lip radius.
  curve.spill_level = kInf;
  for (int ix = 0; ix < g.nx; ++ix) {
    const int c = g.Index(ix, g.nz - 1);
    const double xa = std::max(g.x0 + ix * g.sx, -g.lip_radius);
    const double xb = std::min(g.x0 + (ix + 1) * g.sx, g.lip_radius);
    if (xa > xb || !std::isfinite(best[c])) continue;
    curve.spill_level = std::min(curve.spill_level, std::max(best[c], g.height * ct - xb * st));
  }
  POURPLAN_DEMAND(std::isfinite(curve.spill_level));

  curve.level_lo = level_lo;
  curve.level_step = (level_hi - level_lo) / (levels - 1);
  std::vector<double> partial(levels, 0.0), full(levels + 1, 0.0);
  curve.capacity = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double w = g.weight[c];
    if (w <= 0.0 || !std::isfinite(best[c])) continue;
    const int ix = static_cast<int>(c) % g.nx, iz = static_cast<int>(c) / g.nx;
    const double h0 = hmin_of(ix, iz);
    if (curve.spill_level >= best[c]) {
      curve.capacity += w * BelowFraction(curve.spill_level - h0, p_extent, q_extent);
    }
    int k = std::max(0, static_cast<int>(std::ceil((best[c] - level_lo) / curve.level_step)));
    for (; k < levels; ++k) {
      const double t = level_lo + k * curve.level_step - h0;
      if (t >= p_extent + q_extent) {
        full[k] += w;
        break;
      }
      partial[k] += w * BelowFraction(t, p_extent, q_extent);
    }
  }
  curve.volume.resize(levels);
  double running = 0.0;
  for (int k = 0; k < levels; ++k) {
    running += full[k];
    curve.volume[k] = running + partial[k];
  }
  // Guard monotonicity against rounding in the sums.
  for (int k = 1; k < levels; ++k) curve.volume[k] = std::max(curve.volume[k], curve.volume[k - 1]);
  return curve;
}

}  // namespace pourplan::geometry
