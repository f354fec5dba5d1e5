// libFuzzer targets for every file the user hands pourplan: one executable per loader, chosen
// by POURPLAN_FUZZ_LOADER at compile time (tests/fuzz/CMakeLists.txt). The contract under
// test (docs/cli.md): bad input is an InputError, which the CLI prints as one located line;
// anything else escaping a loader (another exception, a crash, a hang, a sanitizer report) is
// a finding. Loaders read paths, so each input is written to a file first, in a scratch
// folder whose robots/, containers/ and models/ link to the built-in data, so that a scene
// mutated from a built-in one still resolves its relative paths.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "pourplan/common/error.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/identify/sample_file.h"
#include "pourplan/robot/robot_model.h"
#include "pourplan/scene/container_file.h"
#include "pourplan/scene/model_file.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/pose_file.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/tilt_file.h"

namespace {
namespace fs = std::filesystem;

enum Loader { kContainer, kScene, kPose, kTilt, kModel, kSamples, kPlan, kUrdf };
constexpr Loader kLoader = static_cast<Loader>(POURPLAN_FUZZ_LOADER);
constexpr const char* kExtension[] = {".yaml", ".yaml", ".csv", ".csv", ".yaml", ".json", ".json", ".urdf"};

fs::path Scratch() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("pourplan_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "scenes");
    for (const char* sub : {"robots", "containers", "models"}) {
      std::error_code ec;
      fs::create_directory_symlink(fs::path(POURPLAN_DATA_DIR) / sub, d / sub, ec);
    }
    return d;
  }();
  return dir;
}

void Load(const fs::path& path, const std::string& text) {
  using namespace pourplan;
  switch (kLoader) {
    case kContainer: {
      const geometry::Container c = scene::LoadContainerFile(path);
      // A coarse build: the tables' own invariants are fuzzed too (a radius of 1e300 once
      // aborted in the watershed).
      geometry::TableOptions o;
      o.theta_step_deg = 1.0;
      o.volume_samples = 5;
      o.slice_cells = 16;
      o.flood_levels = 64;
      (void)geometry::ContainerTables::Build(c, o);
      break;
    }
    case kScene: (void)scene::LoadSceneFile(path); break;
    case kPose: (void)scene::LoadPoseFile(path); break;
    case kTilt: (void)scene::LoadTiltFile(path); break;
    case kModel: (void)scene::LoadModelFile(path); break;
    case kSamples: (void)identify::LoadSampleSet(path); break;
    case kPlan: (void)scene::LoadPlanFile(path); break;
    case kUrdf:
      (void)robot::RobotModel::FromUrdfString(text, "fuzz.urdf", "panda_link0", "panda_flange");
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fs::path path = Scratch() / "scenes" / (std::string("input") + kExtension[kLoader]);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  try {
    Load(path, text);
  } catch (const pourplan::InputError&) {
    // The contract: a located, one-line error.
  }
  return 0;
}
