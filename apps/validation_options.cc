#include "validation_options.h"

#include <string>
#include <utility>

#include "pourplan/common/error.h"
#include "pourplan/common/format.h"

namespace pourplan::apps {

fluid::SimulatorOptions::Transfer ParseTransfer(const std::string& text) {
  if (text == "flip") return fluid::SimulatorOptions::Transfer::kFlip;
  if (text == "apic") return fluid::SimulatorOptions::Transfer::kApic;
  throw InputError("--transfer: expected flip or apic, found '" + text + "'");
}

bool ParseWalls(const std::string& text) {
  if (text == "hold") return false;
  if (text == "separate") return true;
  throw InputError("--walls: expected hold or separate, found '" + text + "'");
}

double CheckWallFriction(double value) {
  if (!(value >= 0 && value <= 1))
    throw InputError("--wall-friction: expected a skin-friction coefficient in [0, 1], found " +
                     FormatNumber(value));
  return value;
}

double CheckCfl(double value) {
  if (!(value > 0 && value <= 5))
    throw InputError("--cfl: expected a number of cells in (0, 5], found " + FormatNumber(value));
  return value;
}

double CheckCflOutliers(double value) {
  if (!(value >= 0 && value <= fluid::kMaxCflOutliers))
    throw InputError("--cfl-outliers: expected a share in [0, " + FormatNumber(fluid::kMaxCflOutliers) +
                     "], found " + FormatNumber(value));
  return value;
}

void ValidateValidationOptions(const scene::ValidationOptions& options) {
  try {
    options.Validate();
  } catch (const InputError& e) {
    std::string m = e.what();
    for (const auto& [field, option] : {std::pair<std::string, std::string>{"validation: dx_m", "--dx"},
                                        {"validation: settle_s", "--settle-seconds"},
                                        {"validation: max_settle_s", "--max-settle-seconds"},
                                        {"validation: fps", "--fps"},
                                        {"validation: view_fps", "--view-fps"},
                                        {"validation: view_particles", "--view-particles"},
                                        {"validation: wall_friction", "--wall-friction"},
                                        {"validation: cfl_outliers", "--cfl-outliers"},
                                        {"validation: cfl", "--cfl"}})
      if (m.rfind(field, 0) == 0) m = option + m.substr(field.size());
    throw InputError(m);
  }
}

void ValidateDxOption(double dx) {
  scene::ValidationOptions options;
  options.dx_m = dx;
  ValidateValidationOptions(options);
}

}  // namespace pourplan::apps
