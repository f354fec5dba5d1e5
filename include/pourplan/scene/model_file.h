#pragma once
/// \file
/// Files of identified reduced models (YAML, docs/identify.md) and liquid files. A model
/// file records what it was made from (container and its content hash, liquid, cell size,
/// pours, seed), every fitted form with its training and held-out errors, which form the
/// planner uses, and the exact command with its wall time.

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "pourplan/model/identification.h"

namespace pourplan::scene {

struct ModelQuality {
  model::FitQuality training;
  std::optional<model::FitQuality> held_out;         ///< none when no pour was held out
  std::optional<double> held_out_max_volume_error;   ///< worst over held-out pours, of |B|-relative
  std::optional<double> held_out_mean_volume_error;  ///< of the initial volume, fractions
  /// K-fold cross-validation over the training pours (each fold refitted on the others and
  /// replayed): the same volume errors, over every training pour. None when not run (fewer
  /// than 2 training pours per fold, or files made before it).
  int cross_validation_folds = 0;
  std::optional<double> cross_validation_max_volume_error;
  std::optional<double> cross_validation_mean_volume_error;
  /// The standing stop test (identify::StopTestPour: pour-and-stop motions never fitted),
  /// each pour replayed from its first measured volume; shares of its fill. None when the
  /// run made no stop-test pours (and in files made before it).
  struct StopTest {
    int pours = 0;
    double max_volume_error = 0.0;         ///< largest |predicted - simulated| over time, worst pour
    double max_final_volume_error = 0.0;   ///< largest |predicted - simulated| poured at the end
    double mean_final_volume_error = 0.0;  ///< ... its mean over the pours
  };
  std::optional<StopTest> stop_test;
};

/// One fitted form of the model and how well it did.
struct FittedForm {
  model::ModelCoefficients coefficients;
  ModelQuality quality;
};

/// The forms a model file holds, in file order (also their index in ModelFile::forms).
inline constexpr std::array<model::ModelForm, 3> kModelForms = {
    model::ModelForm::kPaper, model::ModelForm::kDischarge, model::ModelForm::kLagged};

struct ModelFile {
  std::string container_name, container_hash;
  model::Liquid liquid;
  double dx = 0.0;
  int runs = 0;            ///< pours the fit used (training and held out)
  int runs_requested = 0;  ///< pours asked for (127 by default)
  int held_out_runs = 0;
  unsigned seed = 1;
  int samples = 0, outflow_samples = 0;
  model::ModelForm use = model::ModelForm::kPaper;   ///< the form the planner uses
  std::array<FittedForm, kModelForms.size()> forms;  ///< indexed by model::ModelForm
  std::string command;
  double wall_seconds = 0.0;  ///< simulation and fit, all shards together
  std::string note;

  FittedForm& Form(model::ModelForm f) { return forms[static_cast<std::size_t>(f)]; }
  const FittedForm& Form(model::ModelForm f) const { return forms[static_cast<std::size_t>(f)]; }
  /// The coefficients of the form in `use`.
  const model::ModelCoefficients& Selected() const { return Form(use).coefficients; }
};

void SaveModelFile(const ModelFile& m, const std::filesystem::path& path);
/// Throws InputError "FILE:LINE: KEY: expected ..., found ..." for a malformed file.
ModelFile LoadModelFile(const std::filesystem::path& path);

/// Liquid files: `name`, `density` [kg/m^3] > 0, `viscosity` [Pa s] >= 0.
model::Liquid LoadLiquidFile(const std::filesystem::path& path);
/// A liquid file path or a built-in name (data/liquids/NAME.yaml).
model::Liquid LoadLiquidArgument(const std::string& argument);

}  // namespace pourplan::scene
