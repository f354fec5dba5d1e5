#include "pourplan/model/identification.h"

#include <Eigen/Dense>
#include <cmath>

#include "pourplan/common/error.h"

namespace pourplan::model {

bool IsOutflowSample(const PourSample& s) {
  return s.left > 0 && std::isfinite(s.v_out);
}

FitQuality EvaluateSpeed(const ModelCoefficients& m, const std::vector<PourSample>& samples) {
  FitQuality q;
  double sum = 0, sum_sq = 0, err_sq = 0;
  for (const auto& s : samples) {
    if (!IsOutflowSample(s)) continue;
    const double g = OutflowSpeed(m, s.theta, s.dh_table);
    ++q.samples;
    sum += s.v_out;
    sum_sq += s.v_out * s.v_out;
    err_sq += (g - s.v_out) * (g - s.v_out);
  }
  if (q.samples == 0) return q;
  const double n = q.samples, mean = sum / n;
  const double total = sum_sq - n * mean * mean;
  q.rmse = std::sqrt(err_sq / n);
  q.relative_rmse = mean > 0 ? q.rmse / mean : 0.0;
  q.r2 = total > 0 ? 1.0 - err_sq / total : 0.0;
  return q;
}

ModelCoefficients FitModel(const std::vector<PourSample>& samples, ModelForm form, FitQuality* quality) {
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
  for (std::size_t i = 0; i < used.size(); ++i) {
    const auto r = Regressors(used[i]->theta, used[i]->dh_table);
    for (int c = 0; c < 6; ++c) x(static_cast<Eigen::Index>(i), c) = r[static_cast<std::size_t>(c)];
    y(static_cast<Eigen::Index>(i)) = used[i]->v_out;
  }
  const Eigen::VectorXd c = x.colPivHouseholderQr().solve(y);
  ModelCoefficients m;
  m.form = form;
  for (int k = 0; k < 6; ++k) m.g[static_cast<std::size_t>(k)] = c(k);
  if (form == ModelForm::kDischarge) {
    // kappa minimises sum (poured - kappa A g dt)^2 over every step with A > 0.
    double num = 0, den = 0;
    for (const auto& s : samples) {
      if (!(s.area > 0)) continue;
      const double flow = s.area * std::max(0.0, OutflowSpeed(m, s.theta, s.dh_table)) * s.dt;
      num += flow * (s.vol_before - s.vol);
      den += flow * flow;
    }
    m.discharge = den > 0 ? num / den : 1.0;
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
