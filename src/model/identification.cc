#include "pourplan/model/identification.h"

#include <Eigen/Dense>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan::model {

bool IsOutflowSample(const PourSample& s) {
  return s.left > 0 && std::isfinite(s.v_out);
}

FitQuality EvaluateSpeed(const ModelCoefficients& m, const std::vector<PourSample>& samples) {
  // Weighted by the particles that left: each sample's v_out is the mean over them.
  FitQuality q;
  double weight = 0, sum = 0, sum_sq = 0, err_sq = 0;
  for (const auto& s : samples) {
    if (!IsOutflowSample(s)) continue;
    const double g = OutflowSpeed(m, s.theta, s.dh_table), w = s.left;
    ++q.samples;
    weight += w;
    sum += w * s.v_out;
    sum_sq += w * s.v_out * s.v_out;
    err_sq += w * (g - s.v_out) * (g - s.v_out);
  }
  if (q.samples == 0) return q;
  const double mean = sum / weight;
  const double total = sum_sq - weight * mean * mean;
  q.rmse = std::sqrt(err_sq / weight);
  q.relative_rmse = mean > 0 ? q.rmse / mean : 0.0;
  q.r2 = total > 0 ? 1.0 - err_sq / total : 0.0;
  return q;
}

ModelCoefficients FitModel(const std::vector<PourSample>& samples, ModelForm form,
                           const geometry::ContainerTables* tables, FitQuality* quality) {
  std::vector<const PourSample*> used;
  for (const auto& s : samples) {
    if (IsOutflowSample(s)) used.push_back(&s);
  }
  if (used.size() < 12) {
    throw InputError(
        "identification: expected at least 12 samples where liquid leaves the container, found " +
        std::to_string(used.size()) + " (more or longer pours are needed)");
  }
  Eigen::MatrixXd x(static_cast<Eigen::Index>(used.size()), 6);
  Eigen::VectorXd y(static_cast<Eigen::Index>(used.size()));
  // Weighted least squares: a sample's v_out is the mean of `left` particle speeds, so its
  // weight is `left` (rows scaled by its square root).
  for (std::size_t i = 0; i < used.size(); ++i) {
    const auto r = Regressors(used[i]->theta, used[i]->dh_table);
    const double w = std::sqrt(static_cast<double>(used[i]->left));
    for (int c = 0; c < 6; ++c) x(static_cast<Eigen::Index>(i), c) = w * r[static_cast<std::size_t>(c)];
    y(static_cast<Eigen::Index>(i)) = w * used[i]->v_out;
  }
  const Eigen::VectorXd c = x.colPivHouseholderQr().solve(y);
  ModelCoefficients m;
  m.form = form;
  for (int k = 0; k < 6; ++k) m.g[static_cast<std::size_t>(k)] = c(k);
  if (form == ModelForm::kDischarge) {
    if (tables == nullptr)
      throw InputError("identification: the discharge form needs the container's tables");
    // kappa(theta) = k0 + k1 w by linear least squares of the volume that left B in each
    // outflow sample against F = A g dt: minimise sum (poured - (k0 + k1 w) F)^2.
    Eigen::Matrix2d n = Eigen::Matrix2d::Zero();
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    for (const auto* sp : used) {
      const PourSample& s = *sp;
      if (!(s.area > 0)) continue;
      const double f = s.area * std::max(0.0, OutflowSpeed(m, s.theta, s.dh_table)) * s.dt;
      const Eigen::Vector2d row(f, f * TiltFeature(s.theta));
      n += row * row.transpose();
      r += row * (s.vol_before - s.vol);
    }
    const Eigen::Vector2d k =
        n.determinant() > 0 ? Eigen::Vector2d(n.ldlt().solve(r)) : Eigen::Vector2d(1.0, 0.0);
    // One-step fits under-rate what whole pours need (Eq. Pred's volume feeds back into A),
    // so the shape k1 / k0 is kept and the scale refitted on whole pours: the scale c that
    // minimises the squared error of the volume replayed on each training pour's own theta(t),
    // by golden-section search over log c in [log 0.1, log 10].
    std::vector<std::vector<PourSample>> pours;
    for (const auto& s : samples) {
      if (pours.empty() || pours.back().back().pour != s.pour) pours.emplace_back();
      pours.back().push_back(s);
    }
    auto cost = [&](double log_c) {
      ModelCoefficients trial = m;
      trial.discharge = std::exp(log_c) * k(0);
      trial.discharge_tilt = std::exp(log_c) * k(1);
      double sum = 0.0;
      for (const auto& pour : pours) {
        const VolumeReplay rep = ReplayVolume(*tables, trial, pour);
        for (std::size_t i = 0; i < rep.simulated.size(); ++i) {
          const double e = rep.predicted[i] - rep.simulated[i];
          sum += e * e;
        }
      }
      return sum;
    };
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = std::log(0.1), hi = std::log(10.0);
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    double f1 = cost(x1), f2 = cost(x2);
    for (int it = 0; it < 30; ++it) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = cost(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = cost(x2);
      }
    }
    const double scale = std::exp(0.5 * (lo + hi));
    m.discharge = scale * k(0);
    m.discharge_tilt = scale * k(1);
  }
  if (quality != nullptr) *quality = EvaluateSpeed(m, samples);
  return m;
}

VolumeReplay ReplayVolume(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                          const std::vector<PourSample>& pour_samples) {
  if (pour_samples.empty()) throw InputError("identification: replay of a pour without samples");
  std::vector<double> theta, dt;
  for (const auto& s : pour_samples) {
    theta.push_back(s.theta);
    dt.push_back(s.dt);
  }
  const double vol0 = pour_samples.front().vol_before;
  const auto steps = Rollout(tables, m, theta, dt, std::min(vol0, tables.bounding_volume()));
  VolumeReplay r;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    r.time.push_back(pour_samples[i].time);
    r.simulated.push_back(pour_samples[i].vol);
    r.predicted.push_back(steps[i].vol);
    if (vol0 > 0) {
      r.max_error_fraction =
          std::max(r.max_error_fraction, std::abs(steps[i].vol - pour_samples[i].vol) / vol0);
    }
  }
  if (vol0 > 0) r.poured_error_fraction = (pour_samples.back().vol - steps.back().vol) / vol0;
  return r;
}

bool IsHeldOut(int pour, double held_out_fraction) {
  if (held_out_fraction <= 0) return false;
  const int stride = std::max(1, static_cast<int>(std::lround(1.0 / held_out_fraction)));
  return pour % stride == stride - 1;
}

}  // namespace pourplan::model
