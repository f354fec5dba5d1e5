#include "pourplan/model/identification.h"

#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "pourplan/common/error.h"

namespace pourplan::model {

bool IsOutflowSample(const PourSample& s) {
  return s.left > 0 && std::isfinite(s.v_out);
}

namespace {

// Samples in time order, pour by pour.
std::vector<std::vector<PourSample>> SplitPours(const std::vector<PourSample>& samples) {
  std::vector<std::vector<PourSample>> pours;
  for (const auto& s : samples) {
    if (pours.empty() || pours.back().back().pour != s.pour) pours.emplace_back();
    pours.back().push_back(s);
  }
  return pours;
}

// What g and kappa see at each sample: the tilt, and dh and A there at the sample's starting
// volume. Without a lag that is the sample's own theta and its table values; with one, the
// liquid's tilt phi (run along each pour from its first theta) and the tables at phi.
struct SpeedInput {
  double theta, dh, area;
  double lead = 0.0;  ///< the sample's theta - phi (0 without a lag)
};
std::vector<SpeedInput> SpeedInputs(const ModelCoefficients& m, const std::vector<PourSample>& samples,
                                    const geometry::ContainerTables* tables) {
  std::vector<SpeedInput> in(samples.size());
  const bool lagged = m.HasLag();
  if (lagged && tables == nullptr)
    throw InputError("identification: the lagged form needs the container's tables");
  LiquidTilt tilt;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PourSample& s = samples[i];
    if (!lagged) {
      in[i] = {s.theta, s.dh_table, s.area};
      continue;
    }
    const bool first = i == 0 || samples[i - 1].pour != s.pour;
    if (first) tilt = {s.theta, 0.0};
    StepLiquidTilt(m, &tilt, s.theta, s.dt);
    const double phi = tilt.phi;
    double vol = std::min(s.vol_before, tables->bounding_volume());
    if (m.spin_head != 0 && s.pivot.allFinite()) {  // as Rollout reads the tables
      vol = SpinReadVolume(*tables, m, s.theta, first ? s.theta : samples[i - 1].theta, s.dt, phi, 0.0, vol,
                           s.pivot);
    }
    const geometry::TableSample t = tables->Lookup(phi, vol);
    in[i] = {phi, t.dh_m, t.area_m2, s.theta - phi};
  }
  return in;
}

// The first `terms` coefficients of g (the rest 0): weighted linear least squares
// (column-pivoting QR) on the outflow samples; a sample's v_out is the mean of `left`
// particle speeds, so its weight is `left` (rows scaled by its square root).
std::array<double, 9> FitSpeed(const std::vector<PourSample>& samples, const std::vector<SpeedInput>& in,
                               int terms) {
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (IsOutflowSample(samples[i])) used.push_back(i);
  }
  Eigen::MatrixXd x(static_cast<Eigen::Index>(used.size()), terms);
  Eigen::VectorXd y(static_cast<Eigen::Index>(used.size()));
  for (std::size_t row = 0; row < used.size(); ++row) {
    const std::size_t i = used[row];
    const auto r = Regressors(in[i].theta, in[i].dh);
    const double w = std::sqrt(static_cast<double>(samples[i].left));
    for (int c = 0; c < terms; ++c) x(static_cast<Eigen::Index>(row), c) = w * r[static_cast<std::size_t>(c)];
    y(static_cast<Eigen::Index>(row)) = w * samples[i].v_out;
  }
  const Eigen::VectorXd c = x.colPivHouseholderQr().solve(y);
  std::array<double, 9> g{};
  for (int k = 0; k < terms; ++k) g[static_cast<std::size_t>(k)] = c(k);
  return g;
}

// Golden-section search for the minimum of f over [lo, hi].
template <class F>
double GoldenMinimum(F&& f, double lo, double hi, int iterations) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < iterations; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

// Nelder-Mead minimum of f from x0, first steps `step` along each axis; `evaluations` calls
// of f at most.
template <class F>
Eigen::VectorXd NelderMead(F&& f, const Eigen::VectorXd& x0, double step, int evaluations) {
  const Eigen::Index n = x0.size();
  std::vector<Eigen::VectorXd> p(static_cast<std::size_t>(n + 1), x0);
  for (Eigen::Index d = 0; d < n; ++d) p[static_cast<std::size_t>(d + 1)](d) += step;
  std::vector<double> v;
  for (const auto& x : p) v.push_back(f(x));
  int used = static_cast<int>(n + 1);
  std::vector<std::size_t> o(p.size());
  while (used < evaluations) {
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    const std::size_t best = o.front(), worst = o.back(), second = o[o.size() - 2];
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i + 1 < o.size(); ++i) c += p[o[i]];
    c /= static_cast<double>(n);
    const Eigen::VectorXd xr = c + (c - p[worst]);
    const double fr = f(xr);
    ++used;
    if (fr < v[best]) {
      const Eigen::VectorXd xe = c + 2.0 * (c - p[worst]);
      const double fe = f(xe);
      ++used;
      p[worst] = fe < fr ? xe : xr;
      v[worst] = std::min(fe, fr);
    } else if (fr < v[second]) {
      p[worst] = xr;
      v[worst] = fr;
    } else {
      const Eigen::VectorXd xc = c + 0.5 * (p[worst] - c);
      const double fc = f(xc);
      ++used;
      if (fc < v[worst]) {
        p[worst] = xc;
        v[worst] = fc;
      } else {  // shrink towards the best
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (i == best) continue;
          p[i] = p[best] + 0.5 * (p[i] - p[best]);
          v[i] = f(p[i]);
          ++used;
        }
      }
    }
  }
  return p[static_cast<std::size_t>(std::min_element(v.begin(), v.end()) - v.begin())];
}

// Sum over the pours of the squared error of Eq. Pred's replayed volume [m^6].
double ReplayCost(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                  const std::vector<std::vector<PourSample>>& pours) {
  double sum = 0.0;
  for (const auto& pour : pours) {
    const VolumeReplay rep = ReplayVolume(tables, m, pour);
    for (std::size_t i = 0; i < rep.simulated.size(); ++i) {
      const double e = rep.predicted[i] - rep.simulated[i];
      sum += e * e;
    }
  }
  return sum;
}

// kappa's coefficients in a vector: (k0, k1), and k2 for the lagged form; with `head_terms`
// also k3, k4, k5 (the lagged form's head terms). WithKappa takes either size back.
Eigen::VectorXd KappaOf(const ModelCoefficients& m, bool head_terms = false) {
  Eigen::VectorXd k(m.form != ModelForm::kLagged ? 2 : head_terms ? 6 : 3);
  k(0) = m.discharge;
  k(1) = m.discharge_tilt;
  if (k.size() >= 3) k(2) = m.discharge_lead;
  if (k.size() == 6) k.tail(3) << m.discharge_head, m.discharge_head_tilt, m.discharge_tilt2;
  return k;
}
ModelCoefficients WithKappa(ModelCoefficients m, const Eigen::VectorXd& k) {
  m.discharge = k(0);
  m.discharge_tilt = k(1);
  m.discharge_lead = k.size() >= 3 ? k(2) : 0.0;
  m.discharge_head = k.size() == 6 ? k(3) : 0.0;
  m.discharge_head_tilt = k.size() == 6 ? k(4) : 0.0;
  m.discharge_tilt2 = k.size() == 6 ? k(5) : 0.0;
  return m;
}

// The lagged form's lag as the fit's unknowns: (log tau) for the first-order lag, (log omega,
// zeta) for the second-order one, read back within their bounds (tau 1 ms to 0.5 s, omega 3
// to 80 rad/s, zeta 0.1 to 2).
ModelCoefficients WithLag(ModelCoefficients m, bool second_order, const Eigen::VectorXd& x) {
  if (second_order) {
    m.slosh_frequency = std::exp(std::clamp(x(0), std::log(3.0), std::log(80.0)));
    m.slosh_damping = std::clamp(x(1), 0.1, 2.0);
  } else {
    m.lag_seconds = std::exp(std::clamp(x(0), std::log(0.001), std::log(0.5)));
  }
  return m;
}

// kappa = k0 + k1 w (+ k2 (theta - phi), lagged form) for `m` (g already fitted): the shape
// by linear least squares of the volume that left B in each outflow sample against
// F = A g dt, minimising sum (poured - kappa F)^2. One-step fits under-rate what whole pours
// need (Eq. Pred's own volume feeds back into A), so the shape is kept and the scale refitted
// on whole pours: the scale c that minimises the replayed volume's squared error, by
// golden-section search over log c in [log 0.1, log 10]. Returns that error.
double FitDischarge(const std::vector<PourSample>& samples, const std::vector<SpeedInput>& in,
                    const geometry::ContainerTables& tables,
                    const std::vector<std::vector<PourSample>>& pours, ModelCoefficients* m) {
  const Eigen::Index n_k = KappaOf(*m).size();
  Eigen::MatrixXd n = Eigen::MatrixXd::Zero(n_k, n_k);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n_k);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PourSample& s = samples[i];
    if (!IsOutflowSample(s) || !(in[i].area > 0)) continue;
    const double f = in[i].area * std::max(0.0, OutflowSpeed(*m, in[i].theta, in[i].dh)) * s.dt;
    Eigen::VectorXd row(n_k);
    row(0) = f;
    row(1) = f * TiltFeature(in[i].theta);
    if (n_k == 3) row(2) = f * in[i].lead;
    n += row * row.transpose();
    r += row * (s.vol_before - s.vol);
  }
  Eigen::VectorXd k = Eigen::VectorXd::Zero(n_k);
  k(0) = 1.0;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && n.determinant() > 0) k = ldlt.solve(r);
  auto with_scale = [&](double log_c) { return WithKappa(*m, std::exp(log_c) * k); };
  const double log_c = GoldenMinimum([&](double x) { return ReplayCost(tables, with_scale(x), pours); },
                                     std::log(0.1), std::log(10.0), 30);
  *m = with_scale(log_c);
  return ReplayCost(tables, *m, pours);
}

// The replayed volume's error at every sample of every pour [ml], as a function of a vector
// of unknowns (`model` maps it to the coefficients), for Levenberg-Marquardt (Eigen's MINPACK
// port). The Jacobian by forward differences, steps 1e-4 max(1, |x|) (the tables are
// interpolated linearly, so much smaller steps would see their kinks), its columns in
// parallel; each column is a replay of its own, so the result does not depend on the threads.
struct WholePourResiduals : Eigen::DenseFunctor<double> {
  WholePourResiduals(int unknowns, int residuals, const geometry::ContainerTables& t,
                     const std::vector<std::vector<PourSample>>& p,
                     std::function<ModelCoefficients(const Eigen::VectorXd&)> coefficients)
      : Eigen::DenseFunctor<double>(unknowns, residuals),
        tables(&t),
        pours(&p),
        model(std::move(coefficients)) {}
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    const ModelCoefficients m = model(x);
    Eigen::Index k = 0;
    for (const auto& pour : *pours) {
      const VolumeReplay rep = ReplayVolume(*tables, m, pour);
      for (std::size_t i = 0; i < rep.simulated.size(); ++i)
        r(k++) = 1e6 * (rep.predicted[i] - rep.simulated[i]);
    }
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jac) const {
    Eigen::VectorXd r0(values());
    (*this)(x, r0);
    tbb::parallel_for(0, static_cast<int>(x.size()), [&](int j) {
      Eigen::VectorXd xj = x, rj(values());
      const double h = 1e-4 * std::max(1.0, std::abs(x(j)));
      xj(j) += h;
      (*this)(xj, rj);
      jac.col(j) = (rj - r0) / h;
    });
    return 0;
  }
  const geometry::ContainerTables* tables;
  const std::vector<std::vector<PourSample>>* pours;
  std::function<ModelCoefficients(const Eigen::VectorXd&)> model;
};

// Levenberg-Marquardt from x on those residuals, at most `iterations` steps; returns the
// minimum found.
Eigen::VectorXd MinimiseReplayError(const WholePourResiduals& f, Eigen::VectorXd x, int iterations) {
  WholePourResiduals functor = f;
  Eigen::LevenbergMarquardt<WholePourResiduals> lm(functor);
  lm.setMaxfev(4 * iterations);
  lm.setFtol(1e-6);
  lm.setXtol(1e-6);
  using Status = Eigen::LevenbergMarquardtSpace::Status;
  Status status = lm.minimizeInit(x);
  if (status != Status::NotStarted) return x;
  status = Status::Running;
  for (int it = 0; it < iterations && status == Status::Running; ++it) status = lm.minimizeOneStep(x);
  return x;
}

}  // namespace

FitQuality EvaluateSpeed(const ModelCoefficients& m, const std::vector<PourSample>& samples,
                         const geometry::ContainerTables* tables) {
  // Weighted by the particles that left: each sample's v_out is the mean over them.
  const std::vector<SpeedInput> in = SpeedInputs(m, samples, tables);
  FitQuality q;
  double weight = 0, sum = 0, sum_sq = 0, err_sq = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const PourSample& s = samples[i];
    if (!IsOutflowSample(s)) continue;
    const double g = OutflowSpeed(m, in[i].theta, in[i].dh), w = s.left;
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

std::vector<SpeedPrediction> PredictSpeeds(const ModelCoefficients& m, const std::vector<PourSample>& samples,
                                           const geometry::ContainerTables* tables) {
  const std::vector<SpeedInput> in = SpeedInputs(m, samples, tables);
  std::vector<SpeedPrediction> out(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out[i].theta_liquid = in[i].theta;
    out[i].v_out =
        in[i].area > 0 ? OutflowSpeed(m, in[i].theta, in[i].dh) : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

ModelCoefficients FitModel(const std::vector<PourSample>& samples, ModelForm form,
                           const geometry::ContainerTables* tables, FitQuality* quality, LagOrder lag) {
  std::size_t outflow = 0;
  for (const auto& s : samples) outflow += IsOutflowSample(s) ? 1 : 0;
  if (outflow < 12) {
    throw InputError(
        "identification: expected at least 12 samples where liquid leaves the container, found " +
        std::to_string(outflow) + " (more or longer pours are needed)");
  }
  if (form != ModelForm::kPaper && tables == nullptr) {
    throw InputError(std::string("identification: the ") + ToString(form) +
                     " form needs the container's tables");
  }
  ModelCoefficients m;
  m.form = form;
  // The lagged form takes in the centrifugal head (its physical size) where every sample
  // knows the point its container turned about.
  const bool pivots =
      std::all_of(samples.begin(), samples.end(), [](const PourSample& s) { return s.pivot.allFinite(); });
  const double spin_head = form == ModelForm::kLagged && pivots ? 1.0 : 0.0;
  m.spin_head = spin_head;
  if (form == ModelForm::kPaper) {
    m.g = FitSpeed(samples, SpeedInputs(m, samples, tables), SpeedTerms(form));
  } else {
    const std::vector<std::vector<PourSample>> pours = SplitPours(samples);
    // For a lag (tau, or omega and zeta of the second-order one): g on what the liquid
    // sees through it, then kappa; the replay error.
    auto fit_at = [&](double tau, ModelCoefficients* out, double omega = 0.0, double zeta = 0.0) {
      ModelCoefficients trial;
      trial.form = form;
      trial.lag_seconds = tau;
      trial.slosh_frequency = omega;
      trial.slosh_damping = zeta;
      trial.spin_head = spin_head;
      const std::vector<SpeedInput> in = SpeedInputs(trial, samples, tables);
      trial.g = FitSpeed(samples, in, SpeedTerms(form));
      const double cost = FitDischarge(samples, in, *tables, pours, &trial);
      if (out != nullptr) *out = trial;
      return cost;
    };
    const bool lagged = form == ModelForm::kLagged;
    const bool first = !lagged || lag != LagOrder::kSecond, second = lagged && lag != LagOrder::kFirst;
    if (!lagged) {
      fit_at(0.0, &m);
    } else if (first) {
      // tau by golden-section search over log tau in [1 ms, 0.5 s] (a cup's slosh period is
      // a few tenths of a second; 1 ms, far under a sample, is no lag: the discharge form).
      const double log_tau = GoldenMinimum([&](double x) { return fit_at(std::exp(x), nullptr); },
                                           std::log(0.001), std::log(0.5), 25);
      fit_at(std::exp(log_tau), &m);
    }
    if (first) {
      // The shape came from single samples, and tau was chosen with it; refine kappa's
      // coefficients together on the whole-pour replay error (Nelder-Mead from there), and for
      // the lagged form tau with them (log tau the first unknown; g refitted at each trial
      // tau, as in the search). On the 127-pour cylinder samples refining k0 and k1 took the
      // lagged form's cross-validated worst volume error from 9.9 % to 7.1 % (docs/identify.md).
      const Eigen::VectorXd k0 = KappaOf(m);
      Eigen::VectorXd x0(k0.size() + (lagged ? 1 : 0));
      if (lagged) x0(0) = std::log(m.lag_seconds);
      x0.tail(k0.size()) = k0;
      auto model_at = [&](const Eigen::VectorXd& x) {
        ModelCoefficients trial = m;
        if (lagged) {
          trial = WithLag(trial, false, x);
          trial.g = FitSpeed(samples, SpeedInputs(trial, samples, tables), SpeedTerms(form));
        }
        return WithKappa(trial, x.tail(k0.size()));
      };
      const Eigen::VectorXd x =
          NelderMead([&](const Eigen::VectorXd& v) { return ReplayCost(*tables, model_at(v), pours); }, x0,
                     0.05, lagged ? 200 : 80);
      m = model_at(x);
    }
    if (lagged) {
      // Then the second-order lag the same way: omega by golden-section search over log omega
      // in [3, 80] rad/s at zeta 0.5 (g and kappa fitted at each), then (log omega, zeta)
      // refined with kappa's coefficients on the replay error, g refitted at each trial.
      ModelCoefficients second_order;
      if (second) {
        const double log_omega =
            GoldenMinimum([&](double v) { return fit_at(0.0, nullptr, std::exp(v), 0.5); }, std::log(3.0),
                          std::log(80.0), 25);
        ModelCoefficients start;
        fit_at(0.0, &start, std::exp(log_omega), 0.5);
        const Eigen::VectorXd k0 = KappaOf(start);
        Eigen::VectorXd y0(2 + k0.size());
        y0(0) = log_omega;
        y0(1) = 0.5;
        y0.tail(k0.size()) = k0;
        auto slosh_at = [&](const Eigen::VectorXd& y) {
          ModelCoefficients trial = WithLag(start, true, y);
          trial.g = FitSpeed(samples, SpeedInputs(trial, samples, tables), SpeedTerms(form));
          return WithKappa(trial, y.tail(k0.size()));
        };
        const Eigen::VectorXd y = NelderMead(
            [&](const Eigen::VectorXd& v) { return ReplayCost(*tables, slosh_at(v), pours); }, y0, 0.1, 250);
        second_order = slosh_at(y);
      }
      // Then kappa's three head terms (s, s w, w^2) with all of kappa and the lag, together
      // on the same replay error by Levenberg-Marquardt (g refitted at each trial lag), from
      // each of the two lags. The search above fits kappa's shape on single samples and then
      // moves a few unknowns at a time; on the 127-pour cylinder samples this step lowered
      // the training pours' squared error by more than half and the cross-validated mean
      // volume error from 2.5 % to 2.0 % (docs/identify.md).
      int residuals = 0;
      for (const auto& pour : pours) residuals += static_cast<int>(pour.size());
      auto refine = [&](const ModelCoefficients& base) {
        const bool second_lag = base.slosh_frequency > 0;
        const int n_lag = second_lag ? 2 : 1;
        const Eigen::VectorXd k = KappaOf(base, true);  // the head terms start at 0
        Eigen::VectorXd z0(n_lag + k.size());
        if (second_lag) {
          z0.head(2) << std::log(base.slosh_frequency), base.slosh_damping;
        } else {
          z0(0) = std::log(base.lag_seconds);
        }
        z0.tail(k.size()) = k;
        auto refined_at = [&, base, second_lag, n_lag](const Eigen::VectorXd& z) {
          ModelCoefficients trial = WithLag(base, second_lag, z);
          trial.g = FitSpeed(samples, SpeedInputs(trial, samples, tables), SpeedTerms(form));
          return WithKappa(trial, z.tail(z.size() - n_lag));
        };
        const WholePourResiduals f(static_cast<int>(z0.size()), residuals, *tables, pours, refined_at);
        return refined_at(MinimiseReplayError(f, z0, 25));
      };
      // Of the candidates (first- or second-order lag, with or without the head terms; 4, 5,
      // 7 and 8 unknowns fitted on whole pours; only one order's two where `lag` says) the
      // one Akaike's criterion prefers, counting one observation per pour (a pour's samples
      // are far from independent): the least n ln(cost) + 2 unknowns. A liquid that follows
      // a first-order lag keeps it.
      std::vector<std::pair<ModelCoefficients, int>> candidates;
      if (first) {
        candidates.emplace_back(m, 4);
        candidates.emplace_back(refine(m), 7);
      }
      if (second) {
        candidates.emplace_back(second_order, 5);
        candidates.emplace_back(refine(second_order), 8);
      }
      const double n = static_cast<double>(pours.size());
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [c, unknowns] : candidates) {
        const double aic = n * std::log(ReplayCost(*tables, c, pours)) + 2.0 * unknowns;
        if (aic < best) {
          best = aic;
          m = c;
        }
      }
    }
  }
  if (quality != nullptr) *quality = EvaluateSpeed(m, samples, tables);
  return m;
}

VolumeReplay ReplayVolume(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                          const std::vector<PourSample>& pour_samples) {
  if (pour_samples.empty()) throw InputError("identification: replay of a pour without samples");
  std::vector<double> theta, dt;
  std::vector<Eigen::Vector2d> pivot;
  bool pivots = true;
  for (const auto& s : pour_samples) {
    theta.push_back(s.theta);
    dt.push_back(s.dt);
    pivot.push_back(s.pivot);
    pivots = pivots && s.pivot.allFinite();
  }
  if (!pivots) pivot.clear();
  const double vol0 = pour_samples.front().vol_before;
  const auto steps = Rollout(tables, m, theta, dt, std::min(vol0, tables.bounding_volume()), pivot);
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
