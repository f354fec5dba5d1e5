#include "pourplan/identify/model_check.h"

#include <chrono>
#include <cmath>

namespace pourplan::identify {

std::optional<double> FlowStopSeconds(const std::vector<double>& time, const std::vector<double>& volume,
                                      double fill) {
  std::optional<double> stop;
  for (std::size_t i = 1; i < time.size() && i < volume.size(); ++i) {
    if (volume[i - 1] - volume[i] > kStopShare * fill) stop = time[i];
  }
  return stop;
}

ModelCheck CheckModel(const geometry::Container& container, const geometry::ContainerTables& tables,
                      const Liquid& liquid, const model::ModelCoefficients& m, PourSpec spec, double dx,
                      const std::function<bool()>& cancelled, const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  spec.kind = PourKind::kStop;  // recorded until the flow has stopped
  ModelCheck c;
  c.pour = SimulatePour(container, tables, liquid, spec, dx, kDefaultSampleSeconds, cancelled, progress);
  c.fill_volume = c.pour.seeded_volume;
  if (c.pour.interrupted || !c.pour.failure.empty() || c.pour.samples.empty()) return c;
  c.replay = model::ReplayVolume(tables, m, c.pour.samples);
  const double fill = c.fill_volume;
  for (std::size_t i = 0; i < c.replay.time.size(); ++i) {
    const double e = (c.replay.predicted[i] - c.replay.simulated[i]) / fill;
    if (std::abs(e) > std::abs(c.max_volume_error)) {
      c.max_volume_error = e;
      c.max_volume_error_seconds = c.replay.time[i];
    }
  }
  c.final_volume_error = (c.replay.predicted.back() - c.replay.simulated.back()) / fill;
  // Both from the volume the replay starts at, at time 0.
  const double vol0 = c.pour.samples.front().vol_before;
  c.simulated_poured = vol0 - c.replay.simulated.back();
  c.predicted_poured = vol0 - c.replay.predicted.back();
  std::vector<double> time = {0.0}, simulated = {vol0}, predicted = {vol0};
  time.insert(time.end(), c.replay.time.begin(), c.replay.time.end());
  simulated.insert(simulated.end(), c.replay.simulated.begin(), c.replay.simulated.end());
  predicted.insert(predicted.end(), c.replay.predicted.begin(), c.replay.predicted.end());
  c.stop_seconds_simulated = FlowStopSeconds(time, simulated, fill);
  c.stop_seconds_predicted = FlowStopSeconds(time, predicted, fill);
  // Recording ends kQuietSeconds after the last particle left; it ran to its limit when it
  // ended sooner than that after the last outflow.
  double last_left = 0.0;
  for (const auto& s : c.pour.samples)
    if (s.left > 0) last_left = s.time;
  c.still_flowing = c.pour.samples.back().time - last_left < kQuietSeconds - 1e-9;
  c.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return c;
}

}  // namespace pourplan::identify
