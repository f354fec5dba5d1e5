#pragma once
/// \file
/// From recorded pours to a model file: every form fitted on the training pours, assessed on
/// the held-out pours, in K-fold cross-validation over the training pours and on the standing
/// stop test, and the form the planner takes chosen. What `pourplan identify` and `identify
/// merge` do between simulating and writing; the commands only parse and print.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pourplan/identify/sample_file.h"
#include "pourplan/scene/model_file.h"

namespace pourplan::identify {

struct FitOptions {
  double held_out = 0.2;                ///< share of the training pours held out, [0, 1)
  std::optional<model::ModelForm> use;  ///< the form the planner takes; none: the best held out
  int runs_requested = 0;               ///< pours asked for (recorded; 0: the set's own)
  double wall_seconds_before = 0.0;     ///< simulation time to add to the fit's own
};

/// One pour's replay: which pour, how fast it tilted, and the model's errors on it, as
/// `pourplan model check` signs them: the model minus the simulator of the volume left, as a
/// share of the volume the replay starts from.
struct PourReplayError {
  PourSpec spec;
  double peak_rate = 0.0;             ///< the fastest tilt rate between samples [rad/s]
  double volume_error = 0.0;          ///< where its magnitude is largest over the pour
  double volume_error_seconds = 0.0;  ///< when [s]
  double final_volume_error = 0.0;    ///< at the last sample
};

/// Volume errors of a model replayed on whole pours (model::ReplayVolume, each from its
/// first measured volume), as shares of each pour's fill; and each pour's own, in the order
/// given.
struct ReplayErrors {
  int pours = 0;
  double max_volume_error = 0.0, mean_volume_error = 0.0;              ///< over time: worst, mean
  double max_final_volume_error = 0.0, mean_final_volume_error = 0.0;  ///< |poured| at the end
  std::vector<PourReplayError> per_pour;
};
ReplayErrors Replay(const geometry::ContainerTables& tables, const model::ModelCoefficients& m,
                    const std::vector<const PourResult*>& pours);

/// K-fold cross-validation folds (pour r of the training pours, in order, is in fold r % K).
inline constexpr int kCrossValidationFolds = 4;

/// Fits and assesses every form (docs/identify.md) and fills a model file (all but
/// `command`, which the caller sets). Throws InputError when the training pours have too few
/// outflow samples for a fit.
scene::ModelFile FitModelFile(const SampleSet& set, const FitOptions& options);

/// The plots of one pour like the paper's figures: error_speed.svg, error_state.svg and
/// synthesis_volume.svg in `dir` (made if missing).
void WritePourPlots(const std::filesystem::path& dir, const PourResult& pour, const std::string& which,
                    const geometry::ContainerTables& tables, const model::ModelCoefficients& m);
/// The names of the files WritePourPlots writes (for checking the folder before any work).
std::vector<std::string> PourPlotNames();
/// The first held-out pour of `set` (as FitModelFile splits it), or none.
const PourResult* FirstHeldOutPour(const SampleSet& set, double held_out);

}  // namespace pourplan::identify
