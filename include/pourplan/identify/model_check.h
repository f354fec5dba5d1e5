#pragma once
/// \file
/// A reduced model checked on one tilt motion against the full simulator: the motion is
/// simulated exactly as identification records a pour (identify::SimulatePour, recorded until
/// the flow has stopped) and predicted by the model from the same first volume (Eq. Pred on
/// the recorded theta(t)). What `pourplan model check` does; docs/identify.md.

#include <functional>
#include <optional>

#include "pourplan/identify/run_pour.h"

namespace pourplan::identify {

struct ModelCheck {
  PourResult pour;             ///< the simulated pour, sample by sample
  model::VolumeReplay replay;  ///< simulated and predicted volume in the cup over time
  double fill_volume = 0.0;    ///< seeded [m^3]
  /// Model minus simulator of the volume left in the cup, shares of the fill: at the end, and
  /// at the time its magnitude is largest (signed).
  double final_volume_error = 0.0;
  double max_volume_error = 0.0;
  double max_volume_error_seconds = 0.0;
  double simulated_poured = 0.0, predicted_poured = 0.0;  ///< [m^3]
  /// When the flow stopped: the end of the last frame in which more than kStopShare of the fill
  /// left (none: nothing ever poured). `still_flowing` when the simulated stream had not
  /// stopped when recording ended (kMaxSettleSeconds after the motion).
  std::optional<double> stop_seconds_simulated, stop_seconds_predicted;
  bool still_flowing = false;
  double wall_seconds = 0.0;
};

/// The share of the fill that must leave in a 1/60 s frame for the flow to count as running
/// (0.1 %: 0.3 ml of a 300 ml fill, 18 ml/s).
inline constexpr double kStopShare = 1e-3;

/// The end of the last frame in which the volume fell by more than kStopShare of `fill`.
std::optional<double> FlowStopSeconds(const std::vector<double>& time, const std::vector<double>& volume,
                                      double fill);

/// Simulates `spec` at `dx` (a pour recorded until its flow stops whatever its kind) and
/// predicts it with `m`. `cancelled` and `progress` as for SimulatePour; an interrupted or
/// failed simulation comes back with `pour.interrupted` or `pour.failure` set and no errors.
ModelCheck CheckModel(const geometry::Container& container, const geometry::ContainerTables& tables,
                      const Liquid& liquid, const model::ModelCoefficients& m, PourSpec spec, double dx,
                      const std::function<bool()>& cancelled = {},
                      const std::function<void(double)>& progress = {});

}  // namespace pourplan::identify
