#pragma once
/// \file
/// The reduced liquid model of the paper (§IV, Eq. Pred and Eq. Model): the state
/// p = (vol, v_out) of the liquid in the held container, stepped along a tilt sequence.
///
///   v_{i+1}   = g(theta_{i+1}, vol_i)
///   vol_{i+1} = vol_i - kappa(theta_{i+1}) * A(theta_{i+1}, vol_i) * v_{i+1} * dt_i
///   g = a s + b s^2 + c s^3 + d w + e w^2 + f w^3,  s = sqrt(2 |g| dh),  w = sin(max(theta - pi/2, 0))
///
/// (the lagged form adds three cross terms to g: + p s w + q s w^2 + r s^2 w).
/// A and dh come from the container's tables (geometry module). kappa is 1 in the paper's
/// model (`ModelForm::kPaper`); `ModelForm::kDischarge` fits it as a discharge factor
/// kappa(theta) = k0 + k1 w: g still predicts the outflow speed (what the planner's stream
/// needs), kappa the share of the flooded area A that the stream really fills.
/// `ModelForm::kLagged` adds that the liquid does not follow a tilt at once: A, dh, e, g and
/// kappa are taken at the tilt the liquid has caught up with, a first-order lag of the
/// container's tilt with time constant tau,
///
///   phi_{i+1} = phi_i + (1 - exp(-dt_i / tau)) (theta_{i+1} - phi_i),   phi_0 = theta_1,
///
/// in place of theta_{i+1} (the state grows to (vol, v_out, phi)), or, where the fit found it
/// worth it, a second-order lag: the liquid's tilt as a damped oscillator driven by the
/// container's, phi'' = omega^2 (theta - phi) - 2 zeta omega phi' (stepped exactly with theta
/// held at theta_{i+1} over the step; the state grows to (vol, v_out, phi, phi')), which can
/// lag a fast start more and then catch up faster than a first-order lag. Its g has the three cross
/// terms above, and its kappa a lead term k2 (theta_{i+1} - phi_{i+1}): the container running
/// ahead of its liquid, and three head terms: kappa = k0 + k1 w + k2 (theta - phi) + k3 s +
/// k4 s w + k5 w^2, a thicker stream filling more of the flooded area, differently as the
/// cup turns over. Where the rollout is told the point the container turns about, the
/// lagged form also takes in the centrifugal head of the turn (`SpinHead`): the tables are
/// read at the volume that raises the liquid's level over the lip by it. This module knows nothing
/// of the simulator: the planner uses it with tables and coefficients alone.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "pourplan/geometry/container_tables.h"

namespace pourplan::model {

enum class ModelForm {
  kPaper,      ///< the paper's six terms, kappa = 1
  kDischarge,  ///< the six terms and a fitted discharge factor kappa on the outflow volume
  kLagged,     ///< kDischarge seen through a lag of the tilt (first-order, time constant tau, or
               ///< second-order, omega and zeta), with g's cross terms and kappa's lead term
};
const char* ToString(ModelForm form);
/// "paper", "discharge" or "lagged"; throws InputError naming `field` otherwise.
ModelForm ParseModelForm(const std::string& text, const std::string& field);

struct ModelCoefficients {
  ModelForm form = ModelForm::kPaper;
  /// a, b, c, d, e, f (the paper's six), then p, q, r of the cross terms s w, s w^2, s^2 w
  /// (kLagged only; 0 in the other forms).
  std::array<double, 9> g{};
  double discharge = 1.0;       ///< kappa at theta <= 90 deg (1 for kPaper)
  double discharge_tilt = 0.0;  ///< kappa(theta) = discharge + discharge_tilt * w (0 for kPaper)
  double discharge_lead = 0.0;  ///< ... + discharge_lead * (theta - phi) [1/rad] (kLagged only)
  /// kLagged's head terms of kappa: ... + discharge_head * s [s/m] + discharge_head_tilt * s w
  /// [s/m] + discharge_tilt2 * w^2 (s = sqrt(2 |g| dh) and w at phi; 0 in the other forms and
  /// in models identified before they were added).
  double discharge_head = 0.0;
  double discharge_head_tilt = 0.0;
  double discharge_tilt2 = 0.0;
  double lag_seconds = 0.0;  ///< tau of kLagged's first-order lag [s] (0: none, or the second-order one)
  /// omega [rad/s] and zeta of kLagged's second-order lag (omega 0: the first-order lag tau).
  double slosh_frequency = 0.0;
  double slosh_damping = 0.0;
  /// How much of the centrifugal head of the turn (`SpinHead`) the lagged form adds to the
  /// liquid's head over the lip: 1 (the physical head) or 0 (none; every form but kLagged,
  /// and models identified before it was added).
  double spin_head = 0.0;
  /// kappa at the liquid's tilt phi with the container `lead` = theta - phi ahead of it and
  /// the Bernoulli speed `s` [m/s] of the head over the lip, at least 0.02 (1 for kPaper).
  double Kappa(double phi, double lead = 0.0, double s = 0.0) const;
  /// How far the first-order lag moves the liquid's tilt towards the container's in a step
  /// dt: 1 - exp(-dt / tau) (1 without a lag).
  double LagGain(double dt) const;
  /// Whether the liquid's tilt lags the container's (kLagged with tau or omega > 0).
  bool HasLag() const;
};

/// The liquid's tilt phi [rad] and its rate [rad/s] (the rate is carried by the second-order
/// lag; with the first-order one it is the last step's mean rate).
struct LiquidTilt {
  double phi = 0.0;
  double rate = 0.0;
};
/// Steps `tilt` over dt with the container held at `theta` (theta itself without a lag) and
/// returns d phi_after / d theta (the lag's gain: 1 - exp(-dt / tau) for the first-order lag).
double StepLiquidTilt(const ModelCoefficients& m, LiquidTilt* tilt, double theta, double dt);

/// The two feature variables of g: s = sqrt(2 |g| dh) [m/s] and w = sin(max(theta - pi/2, 0)).
double BernoulliSpeed(double dh);
double TiltFeature(double theta);
/// The regressors of g at (theta, dh): the paper's six [s, s^2, s^3, w, w^2, w^3], then the
/// cross terms [s w, s w^2, s^2 w] (kPaperSpeedTerms of them in the paper's and discharge
/// forms, kSpeedTerms in the lagged one).
inline constexpr int kPaperSpeedTerms = 6, kSpeedTerms = 9;
std::array<double, 9> Regressors(double theta, double dh);
int SpeedTerms(ModelForm form);

/// g(theta, dh) [m/s], and its partial derivatives when asked.
double OutflowSpeed(const ModelCoefficients& m, double theta, double dh,
                    double* d_dtheta_at_fixed_dh = nullptr, double* d_ddh = nullptr);

/// The centrifugal head [m] at the lip of a container at tilt `theta` [rad] turning at
/// `omega` [rad/s] about `pivot` ([x, z] in the container's frame: a point fixed in the world
/// while it turns): omega^2 (rho_lip^2 - rho_ref^2) / (2 |g|), rho measured from the pivot
/// in the tilt plane, the reference a point of the free surface R_lip from the lip towards
/// the liquid, level with it. Turning about the lip it is -omega^2 R_lip^2 / (2 |g|) (the
/// liquid is flung back from the lip); about a point inside the cup, positive once the lip
/// is further out than the liquid. The tangential part of the turn's acceleration is left
/// to the lag. Partials with respect to theta (omega fixed) and omega when asked.
double SpinHead(const geometry::ContainerTables& tables, double theta, double omega,
                const Eigen::Vector2d& pivot, double* d_dtheta = nullptr, double* d_domega = nullptr);
/// The volume at which the tables at tilt `phi` see the liquid's level `head` [m] higher than
/// at `vol`: vol + head S, S = the free surface's area there (1 / d level / d vol), clamped
/// to [0, |B|] (vol itself where the level does not move with the volume). Its partials with
/// respect to head and phi when asked (0 where clamped).
double HeadShiftedVolume(const geometry::ContainerTables& tables, double phi, double vol, double head,
                         double* d_dhead = nullptr, double* d_dphi = nullptr);
/// The volume the lagged form reads the tables at in a step to `theta` from `previous_theta`
/// over dt, its liquid at `phi` (which moves with theta by `gain`) and `vol` in the cup, the
/// container turning about `pivot`: HeadShiftedVolume(phi, vol, head) with head =
/// spin_head * SpinHead(theta, (theta - previous_theta) / dt, pivot) (pass previous_theta =
/// theta at a pour's first step: at rest). Rollout and the fit both read the tables through
/// it. `head` and the partial with respect to theta (previous_theta and vol fixed) when asked.
double SpinReadVolume(const geometry::ContainerTables& tables, const ModelCoefficients& m, double theta,
                      double previous_theta, double dt, double phi, double gain, double vol,
                      const Eigen::Vector2d& pivot, double* head = nullptr, double* d_dtheta = nullptr);

/// One step of a rollout: the state after step i and the partials the planner needs, taken
/// with the state P held fixed (the paper's inner loop): how v_out, A and e move with this
/// step's theta at the previous step's volume.
struct RolloutStep {
  double theta = 0.0;  ///< the container's tilt theta_{i+1} [rad]
  double theta_liquid =
      0.0;          ///< the tilt the liquid has caught up with, phi_{i+1} (= theta without a lag) [rad]
  double dt = 0.0;  ///< [s]
  double vol_before = 0.0;  ///< vol_i [m^3]
  double vol = 0.0;         ///< vol_{i+1} [m^3]
  double v_out = 0.0;       ///< g(phi_{i+1}, vol_i) where liquid leaves (A > 0), else 0 [m/s]
  double area = 0.0;        ///< A(phi_{i+1}, vol_i) [m^2]
  double dh = 0.0;          ///< dh(phi_{i+1}, vol_i) [m]
  double spin_head = 0.0;   ///< the centrifugal head taken in (0 without a pivot) [m]
  Eigen::Vector2d exit = Eigen::Vector2d::Zero();  ///< e(phi_{i+1}, vol_i): centroid [x, z], tilt frame [m]
  double discharge = 1.0;  ///< kappa(phi_{i+1}, theta_{i+1} - phi_{i+1}, s(dh)) of this step
  double poured = 0.0;     ///< vol_i - vol_{i+1} = min(vol_i, kappa A v_out dt) [m^3]
  /// Partials with respect to this step's container tilt theta_{i+1}, the state (vol_i,
  /// phi_i) held fixed: through phi_{i+1}, whose own partial is the lag gain.
  double d_v_out_d_theta = 0.0;                              ///< [m/s/rad]
  double d_area_d_theta = 0.0;                               ///< [m^2/rad]
  Eigen::Vector2d d_exit_d_theta = Eigen::Vector2d::Zero();  ///< [m/rad]
  double d_discharge_d_theta = 0.0;                          ///< of kappa [1/rad] (0 where clamped)
};

/// Runs Eq. Pred from `vol0` [m^3] along theta_1..theta_N [rad] with steps dt_i [s] (one per
/// theta). The poured volume sums to vol0 - vol_N exactly; vol never goes below 0.
/// `pivot`, empty or one per theta, is the point the container turns about at each step
/// ([x, z], container frame); with it and a model whose spin_head is not 0, each step adds
/// the centrifugal head at the turning rate (theta_{i+1} - theta_i) / dt_i (0 at the first
/// step: the container starts at rest), and A, dh, e and g are read at
/// HeadShiftedVolume(phi_{i+1}, vol_i, head); the partials then include the head's.
/// Throws InputError when the sizes differ, a dt is not positive or vol0 is out of [0, |B|].
std::vector<RolloutStep> Rollout(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                                 const std::vector<double>& theta, const std::vector<double>& dt, double vol0,
                                 const std::vector<Eigen::Vector2d>& pivot = {});
/// The same with one fixed step dt.
std::vector<RolloutStep> Rollout(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                                 const std::vector<double>& theta, double dt, double vol0,
                                 const std::vector<Eigen::Vector2d>& pivot = {});

}  // namespace pourplan::model
