#pragma once
/// \file
/// System identification of the reduced model (paper §IV, Eq. LSR): samples of simulated
/// pours in, coefficients and their errors out. Pure numerics: the pours themselves are made
/// by the identify module with the full simulator.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "pourplan/geometry/container_tables.h"
#include "pourplan/model/reduced_model.h"

namespace pourplan::model {

/// The liquid a model was identified for.
struct Liquid {
  std::string name = "water";
  double density = 1000.0;   ///< [kg/m^3]
  double viscosity = 0.001;  ///< dynamic [Pa s]
};

/// One simulator step of one pour.
struct PourSample {
  int pour = 0;             ///< which pour (0-based, in the order made)
  double time = 0.0;        ///< [s] at the end of the step
  double dt = 0.0;          ///< [s]
  double theta = 0.0;       ///< tilt at the end of the step [rad]
  double vol = 0.0;         ///< volume in B at the end of the step (from particles) [m^3]
  double vol_before = 0.0;  ///< ... at its start [m^3]
  double v_out = 0.0;       ///< mean speed of the particles that left B in this step [m/s]
  int left = 0;             ///< how many left
  double dh_table = 0.0;    ///< dh(theta, vol_before) from the tables [m]
  double dh_dynamic = 0.0;  ///< dh from a cubic fit to the free surface at the lip (NaN if none) [m]
  double area = 0.0;        ///< A(theta, vol_before) from the tables [m^2]
  /// The point the container turns about ([x, z], container frame; fixed in the world), for
  /// the lagged form's centrifugal head; NaN where not known (then no centrifugal head).
  Eigen::Vector2d pivot = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// Samples where liquid leaves (left > 0): the ones Eq. LSR fits.
bool IsOutflowSample(const PourSample& s);

/// Errors over the outflow samples, each weighted by the particles that left in it (a
/// sample's v_out is their mean speed), so that they weigh what carries the volume.
struct FitQuality {
  int samples = 0;
  double r2 = 0.0;             ///< of v_out
  double rmse = 0.0;           ///< v_out RMSE [m/s]
  double relative_rmse = 0.0;  ///< RMSE over the mean measured v_out
};

/// Weighted linear least squares (Eigen column-pivoting QR; weights: the particles that
/// left) of the six coefficients of g on the outflow samples, s from the table dh. With
/// kDischarge, kappa is then fitted on whole pours: its shape k1 / k0 on single samples, its
/// scale to minimise the squared error of Eq. Pred's volume replayed on each pour's own
/// theta(t) (samples in time order, pour by pour). With kLagged, the same for every trial lag
/// tau (g and kappa on what the liquid sees through it), tau chosen by the same replay error
/// (golden-section search over 1 ms to 0.5 s). Both then refine k0 and k1 together on that
/// replay error (Nelder-Mead). The lagged form then fits the second-order lag (omega, zeta)
/// the same way, refines each of the two lags with all of kappa and kappa's head terms on
/// the replay error (Levenberg-Marquardt, g refitted at each trial lag), and keeps the one of
/// the four that Akaike's criterion prefers, one observation per pour (the least n ln(cost) +
/// 2 unknowns); and where every sample knows its pivot it takes in the centrifugal head
/// throughout (spin_head 1). `lag` restricts the lagged form to one order of lag (Akaike's
/// criterion then chooses only whether to take the head terms in); identify chooses the
/// order on held-out pours (docs/identify.md). Both need `tables`; InputError otherwise,
/// and with fewer than 12 outflow samples.
enum class LagOrder { kAkaike, kFirst, kSecond };
ModelCoefficients FitModel(const std::vector<PourSample>& samples, ModelForm form,
                           const geometry::ContainerTables* tables = nullptr, FitQuality* quality = nullptr,
                           LagOrder lag = LagOrder::kAkaike);

/// v_out quality of `m` on the outflow samples of `samples` (pours in time order; the
/// lagged form runs its lag along each pour and needs `tables`, else InputError).
FitQuality EvaluateSpeed(const ModelCoefficients& m, const std::vector<PourSample>& samples,
                         const geometry::ContainerTables* tables = nullptr);

/// What the model sees at each sample and predicts there: the liquid's tilt (the sample's
/// theta without a lag), and g where the tables see outflow at it (NaN elsewhere). Pours in
/// time order; the lagged form needs `tables` (InputError otherwise).
struct SpeedPrediction {
  double theta_liquid = 0.0;  ///< [rad]
  double v_out = 0.0;         ///< [m/s], NaN where A = 0
};
std::vector<SpeedPrediction> PredictSpeeds(const ModelCoefficients& m, const std::vector<PourSample>& samples,
                                           const geometry::ContainerTables* tables = nullptr);

/// Eq. Pred replayed on one pour's own theta(t) and steps, from its first measured volume.
struct VolumeReplay {
  std::vector<double> time, simulated, predicted;  ///< [s], [m^3], [m^3]
  double max_error_fraction = 0.0;                 ///< max_t |predicted - simulated| / initial volume
  double poured_error_fraction = 0.0;  ///< (predicted - simulated poured at the end) / initial volume
};
/// `pour_samples` are one pour's samples in time order. Throws InputError when empty.
VolumeReplay ReplayVolume(const geometry::ContainerTables& tables, const ModelCoefficients& m,
                          const std::vector<PourSample>& pour_samples);

/// Splits pour indices 0..n-1 into training and held-out (every pour whose index falls in the
/// held-out share by a fixed, seed-independent stride: pours 4, 9, 14, ... for 20 %).
bool IsHeldOut(int pour, double held_out_fraction);

}  // namespace pourplan::model
