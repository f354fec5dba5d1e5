#include "pourplan/model/reduced_model.h"

#include <algorithm>
#include <cmath>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"
#include "pourplan/common/math.h"

namespace pourplan::model {

const char* ToString(ModelForm form) {
  switch (form) {
    case ModelForm::kPaper: return "paper";
    case ModelForm::kDischarge: return "discharge";
    case ModelForm::kLagged: return "lagged";
  }
  return "paper";
}

ModelForm ParseModelForm(const std::string& text, const std::string& field) {
  if (text == "paper") return ModelForm::kPaper;
  if (text == "discharge") return ModelForm::kDischarge;
  if (text == "lagged") return ModelForm::kLagged;
  throw InputError(field + ": expected paper, discharge or lagged, found '" + text + "'");
}

double ModelCoefficients::Kappa(double phi, double lead, double s) const {
  if (form == ModelForm::kPaper) return 1.0;
  const double w = TiltFeature(phi);
  return std::max(0.02, discharge + discharge_tilt * w + discharge_lead * lead + discharge_head * s +
                            discharge_head_tilt * s * w + discharge_tilt2 * w * w);
}

double ModelCoefficients::LagGain(double dt) const {
  if (form != ModelForm::kLagged || !(lag_seconds > 0)) return 1.0;
  return -std::expm1(-dt / lag_seconds);
}

bool ModelCoefficients::HasLag() const {
  return form == ModelForm::kLagged && (slosh_frequency > 0 || lag_seconds > 0);
}

double StepLiquidTilt(const ModelCoefficients& m, LiquidTilt* tilt, double theta, double dt) {
  if (m.form == ModelForm::kLagged && m.slosh_frequency > 0) {
    // x = (phi - theta, phi') obeys x' = M x, M = [0 1; -w^2 -2 s], s = zeta w, while theta is
    // held. exp(M dt) = e^{-s dt} (C I + S (M + s I)) by Cayley-Hamilton ((M + s I)^2 = q^2 I,
    // q^2 = s^2 - w^2), C = cosh(q dt), S = sinh(q dt) / q, with their circular (q^2 < 0) and
    // linear (q = 0) limits; eC = e^{-s dt} C and eS = e^{-s dt} S formed without overflow.
    const double w = m.slosh_frequency, s = std::max(0.0, m.slosh_damping) * w, q2 = s * s - w * w;
    const double q = std::sqrt(std::abs(q2));
    double e_c = 0.0, e_s = 0.0;
    if (q * dt < 1e-6) {
      e_c = std::exp(-s * dt);
      e_s = e_c * dt;
    } else if (q2 > 0) {
      const double slow = std::exp(-(s - q) * dt), fast = std::exp(-(s + q) * dt);
      e_c = 0.5 * (slow + fast);
      e_s = 0.5 * (slow - fast) / q;
    } else {
      const double e = std::exp(-s * dt);
      e_c = e * std::cos(q * dt);
      e_s = e * std::sin(q * dt) / q;
    }
    const double x0 = tilt->phi - theta, x1 = tilt->rate;
    tilt->phi = theta + e_c * x0 + e_s * (s * x0 + x1);
    tilt->rate = e_c * x1 + e_s * (-w * w * x0 - s * x1);
    return 1.0 - e_c - s * e_s;
  }
  const double gain = m.LagGain(dt);
  const double step = gain * (theta - tilt->phi);
  tilt->phi += step;
  tilt->rate = step / dt;
  return gain;
}

double BernoulliSpeed(double dh) {
  return std::sqrt(2.0 * kGravity * std::max(0.0, dh));
}

double TiltFeature(double theta) {
  return std::sin(std::max(theta - 0.5 * kPi, 0.0));
}

std::array<double, 9> Regressors(double theta, double dh) {
  const double s = BernoulliSpeed(dh), w = TiltFeature(theta);
  return {s, s * s, s * s * s, w, w * w, w * w * w, s * w, s * w * w, s * s * w};
}

int SpeedTerms(ModelForm form) {
  return form == ModelForm::kLagged ? kSpeedTerms : kPaperSpeedTerms;
}

double OutflowSpeed(const ModelCoefficients& m, double theta, double dh, double* d_dtheta_at_fixed_dh,
                    double* d_ddh) {
  const double s = BernoulliSpeed(dh), w = TiltFeature(theta);
  const auto& c = m.g;
  const double value = c[0] * s + c[1] * s * s + c[2] * s * s * s + c[3] * w + c[4] * w * w +
                       c[5] * w * w * w + c[6] * s * w + c[7] * s * w * w + c[8] * s * s * w;
  if (d_dtheta_at_fixed_dh != nullptr) {
    const double dw = theta > 0.5 * kPi ? std::cos(theta - 0.5 * kPi) : 0.0;
    *d_dtheta_at_fixed_dh =
        (c[3] + 2 * c[4] * w + 3 * c[5] * w * w + c[6] * s + 2 * c[7] * s * w + c[8] * s * s) * dw;
  }
  if (d_ddh != nullptr) {
    // ds/d(dh) = g / s, unbounded as dh -> 0: the head's onset is a kink, taken as 0 there.
    const double ds = s > 1e-9 ? kGravity / s : 0.0;
    *d_ddh = (c[0] + 2 * c[1] * s + 3 * c[2] * s * s + c[6] * w + c[7] * w * w + 2 * c[8] * s * w) * ds;
  }
  return value;
}

double SpinHead(const geometry::ContainerTables& tables, double theta, double omega,
                const Eigen::Vector2d& pivot, double* d_dtheta, double* d_domega) {
  const double r = tables.lip_radius(), k = 0.5 / kGravity;
  const Eigen::Vector2d arm = Eigen::Vector2d(r, tables.height()) - pivot;
  const double c = std::cos(theta), s = std::sin(theta);
  // The lip's horizontal offset from the pivot in the tilt frame; the reference point is r
  // nearer the liquid: rho_lip^2 - rho_ref^2 = x^2 - (x - r)^2.
  const double x = arm.x() * c + arm.y() * s, dx = -arm.x() * s + arm.y() * c;
  const double reach = 2.0 * r * x - r * r;
  if (d_dtheta != nullptr) *d_dtheta = omega * omega * 2.0 * r * dx * k;
  if (d_domega != nullptr) *d_domega = 2.0 * omega * reach * k;
  return omega * omega * reach * k;
}

namespace {
// The free surface's area at (phi, vol) [m^2]: 1 / d level / d vol; 0 where the level does
// not move with the volume.
double SurfaceArea(const geometry::ContainerTables& tables, double phi, double vol) {
  const double d = tables.Lookup(phi, vol).d_level_d_vol;
  return d > 0 ? 1.0 / d : 0.0;
}
}  // namespace

double HeadShiftedVolume(const geometry::ContainerTables& tables, double phi, double vol, double head,
                         double* d_dhead, double* d_dphi) {
  if (d_dhead != nullptr) *d_dhead = 0.0;
  if (d_dphi != nullptr) *d_dphi = 0.0;
  const double area = SurfaceArea(tables, phi, vol);
  const double shifted = vol + head * area;
  if (!(area > 0)) return vol;
  if (shifted <= 0) return 0.0;
  if (shifted >= tables.bounding_volume()) return tables.bounding_volume();
  if (d_dhead != nullptr) *d_dhead = area;
  if (d_dphi != nullptr) {
    // The bilinear tables' d level / d vol is linear in theta within a cell.
    const double h = 1e-6;
    *d_dphi = head * (SurfaceArea(tables, phi + h, vol) - SurfaceArea(tables, phi - h, vol)) / (2 * h);
  }
  return shifted;
}

double SpinReadVolume(const geometry::ContainerTables& tables, const ModelCoefficients& m, double theta,
                      double previous_theta, double dt, double phi, double gain, double vol,
                      const Eigen::Vector2d& pivot, double* head, double* d_dtheta) {
  const double omega = (theta - previous_theta) / dt;
  double h_theta = 0.0, h_omega = 0.0, v_head = 0.0, v_phi = 0.0;
  const double h = m.spin_head * SpinHead(tables, theta, omega, pivot, &h_theta, &h_omega);
  const double read = HeadShiftedVolume(tables, phi, vol, h, &v_head, &v_phi);
  if (head != nullptr) *head = h;
  if (d_dtheta != nullptr) *d_dtheta = v_head * m.spin_head * (h_theta + h_omega / dt) + v_phi * gain;
  return read;
}

std::vector<RolloutStep> Rollout(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                                 const std::vector<double>& theta, const std::vector<double>& dt, double vol0,
                                 const std::vector<Eigen::Vector2d>& pivot) {
  if (theta.size() != dt.size()) {
    throw InputError("rollout: expected one dt per theta, found " + std::to_string(dt.size()) + " and " +
                     std::to_string(theta.size()));
  }
  if (!pivot.empty() && pivot.size() != theta.size()) {
    throw InputError("rollout: expected no pivot or one per theta, found " + std::to_string(pivot.size()) +
                     " and " + std::to_string(theta.size()));
  }
  if (!(vol0 >= 0 && vol0 <= tables.bounding_volume() * (1 + 1e-9))) {
    throw InputError("rollout: vol0: expected [0, " + FormatNumber(tables.bounding_volume()) +
                     "] m^3, found " + FormatNumber(vol0));
  }
  const bool spin = m.form == ModelForm::kLagged && m.spin_head != 0 && !pivot.empty();
  std::vector<RolloutStep> out(theta.size());
  double vol = vol0;
  // The liquid starts at rest, caught up with the cup.
  LiquidTilt tilt{theta.empty() ? 0.0 : theta.front(), 0.0};
  for (std::size_t i = 0; i < theta.size(); ++i) {
    if (!(dt[i] > 0))
      throw InputError("rollout: dt[" + std::to_string(i) + "]: expected > 0 s, found " +
                       FormatNumber(dt[i]));
    RolloutStep& r = out[i];
    r.theta = theta[i];
    r.dt = dt[i];
    r.vol_before = vol;
    const double gain = StepLiquidTilt(m, &tilt, theta[i], dt[i]);  // d phi_{i+1} / d theta_{i+1}
    const double phi = tilt.phi;
    r.theta_liquid = phi;
    // The volume the tables are read at, and its partial with respect to theta_{i+1}.
    double read_vol = vol, d_read_vol = 0.0;
    if (spin) {
      if (!pivot[i].allFinite())
        throw InputError("rollout: pivot[" + std::to_string(i) + "]: expected a finite point");
      read_vol = SpinReadVolume(tables, m, theta[i], i > 0 ? theta[i - 1] : theta[i], dt[i], phi, gain, vol,
                                pivot[i], &r.spin_head, &d_read_vol);
    }
    const geometry::TableSample t = tables.Lookup(phi, read_vol);
    r.area = t.area_m2;
    r.dh = t.dh_m;
    r.exit = t.centroid_m;
    r.d_area_d_theta = gain * t.d_area_d_theta + t.d_area_d_vol * d_read_vol;
    r.d_exit_d_theta = gain * t.d_centroid_d_theta + t.d_centroid_d_vol * d_read_vol;
    if (t.area_m2 > 0) {
      double dg_dtheta = 0.0, dg_ddh = 0.0;
      r.v_out = std::max(0.0, OutflowSpeed(m, phi, t.dh_m, &dg_dtheta, &dg_ddh));
      if (r.v_out > 0) {
        r.d_v_out_d_theta = gain * (dg_dtheta + dg_ddh * t.d_dh_d_theta) + dg_ddh * t.d_dh_d_vol * d_read_vol;
      }
    }
    const double s = BernoulliSpeed(r.dh);
    r.discharge = m.Kappa(phi, theta[i] - phi, s);
    if (m.form != ModelForm::kPaper && r.discharge > 0.02) {  // kappa's partial (0 where clamped)
      const double w = TiltFeature(phi);
      const double dw_dphi = phi > 0.5 * kPi ? std::cos(phi - 0.5 * kPi) : 0.0;
      const double ds_ddh = s > 0 ? kGravity / s : 0.0;
      const double ddh_dtheta = gain * t.d_dh_d_theta + t.d_dh_d_vol * d_read_vol;
      r.d_discharge_d_theta =
          (m.discharge_tilt + m.discharge_head_tilt * s + 2 * m.discharge_tilt2 * w) * dw_dphi * gain +
          m.discharge_lead * (1 - gain) +
          (m.discharge_head + m.discharge_head_tilt * w) * ds_ddh * ddh_dtheta;
    }
    r.poured = std::min(vol, r.discharge * r.area * r.v_out * dt[i]);
    vol -= r.poured;
    r.vol = vol;
  }
  return out;
}

std::vector<RolloutStep> Rollout(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                                 const std::vector<double>& theta, double dt, double vol0,
                                 const std::vector<Eigen::Vector2d>& pivot) {
  return Rollout(tables, m, theta, std::vector<double>(theta.size(), dt), vol0, pivot);
}

}  // namespace pourplan::model
