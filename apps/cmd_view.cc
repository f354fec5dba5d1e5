// pourplan view: a plan (and its validation) as a folder the web viewer opens from disk, or
// serves on 127.0.0.1 (docs/viewer.md).

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/common/format.h"
#include "pourplan/scene/particle_frames.h"
#include "pourplan/scene/plan_file.h"
#include "pourplan/scene/scene.h"
#include "pourplan/scene/validation.h"
#include "pourplan/scene/view_data.h"
#include "view_folder.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct ViewArgs {
  std::string plan, report, out, scene, frames;
  bool serve = false;
  int port = 8080;
};

Json ReadJson(const fs::path& path, const std::string& what) {
  const std::string text = ReadFile(path);
  Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded())
    throw InputError(path.string() + ": expected a JSON " + what + ", found text that is not JSON");
  return j;
}

// A path written in a file: as it is (relative to where the command runs), else relative to the
// folder of the file that names it.
fs::path Resolve(const std::string& written, const fs::path& named_in) {
  std::error_code ec;
  if (fs::exists(written, ec)) return written;
  const fs::path beside = named_in.parent_path() / written;
  if (fs::path(written).is_relative() && fs::exists(beside, ec)) return beside;
  return written;
}

// One request at a time, GET only, files under `root` only; returns when interrupted.
void Serve(const fs::path& root, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw RunFailure("pourplan view --serve: cannot open a socket");
  const int yes = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 16) != 0) {
    ::close(fd);
    throw RunFailure("pourplan view --serve: cannot listen on 127.0.0.1:" + std::to_string(port) +
                     " (in use? give another --port)");
  }
  std::printf("  serving %s on http://127.0.0.1:%d/ (Ctrl-C stops)\n", root.string().c_str(), port);
  std::fflush(stdout);
  while (!Interrupted()) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const int client = ::accept(fd, nullptr, nullptr);
    if (client < 0) continue;
    std::string request;
    char buf[4096];
    while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
      pollfd c{client, POLLIN, 0};
      if (::poll(&c, 1, 2000) <= 0) break;
      const ssize_t got = ::recv(client, buf, sizeof(buf), 0);
      if (got <= 0) break;
      request.append(buf, static_cast<std::size_t>(got));
    }
    const std::string response = HttpResponse(root, request);
    std::size_t sent = 0;
    while (sent < response.size()) {
      const ssize_t w = ::send(client, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
      if (w <= 0) break;
      sent += static_cast<std::size_t>(w);
    }
    ::close(client);
  }
  ::close(fd);
}

int RunView(const ViewArgs& a) {
  if (a.serve && !(a.port >= 1 && a.port <= 65535))
    throw InputError("--port: expected a port in [1, 65535], found " + std::to_string(a.port));
  const fs::path bundle = ViewerBundleDir(POURPLAN_VIEWER_DIR);
  const Json plan_json = ReadJson(a.plan, "plan");
  const scene::LoadedPlan plan = scene::ParsePlan(plan_json, a.plan);
  std::string scene_file = a.scene;
  if (scene_file.empty()) {
    if (!plan_json.contains("scene") || !plan_json["scene"].is_string() ||
        plan_json["scene"].get<std::string>().empty())
      throw InputError(a.plan + ": scene: expected the scene file the plan was made for (or give --scene)");
    scene_file = Resolve(plan_json["scene"].get<std::string>(), a.plan).string();
    std::error_code ec;
    if (!fs::exists(scene_file, ec))
      throw InputError(a.plan + ": scene: the scene file '" + plan_json["scene"].get<std::string>() +
                       "' is not found (give --scene)");
  }
  const scene::Scene sc = scene::LoadSceneFile(scene_file);
  scene::CheckPlanMatchesScene(sc, plan, a.plan);
  Json report;  // null: none
  std::string frames_file = a.frames;
  if (!a.report.empty()) {
    report = ReadJson(a.report, "validation report");
    // A report of another plan would put its particles beside this plan's arm.
    if (report.is_object() && report.contains("motion_seconds") && report["motion_seconds"].is_number() &&
        std::abs(report["motion_seconds"].get<double>() - plan.times_s.back()) > 1e-6)
      throw InputError(a.report + ": motion_seconds: expected the plan's duration " +
                       FormatNumber(plan.times_s.back()) + " s, found " +
                       FormatNumber(report["motion_seconds"].get<double>()) +
                       " s (a report of another plan?)");
    if (frames_file.empty() && report.is_object() && report.contains("particle_frames") &&
        report["particle_frames"].is_string())
      frames_file = Resolve(report["particle_frames"].get<std::string>(), a.report).string();
  } else if (!frames_file.empty()) {
    throw InputError(
        "--frames: expected a validation report beside it (pourplan view PLAN REPORT --frames FILE)");
  }
  const fs::path out = a.out.empty()
                           ? fs::path(a.plan).parent_path() / (fs::path(a.plan).stem().string() + "_view")
                           : fs::path(a.out);
  CheckViewFolder(out, {a.plan, a.report, scene_file, frames_file});

  const Json data = scene::BuildViewData(sc, plan_json, plan, a.plan, report, a.report);
  std::string frames;  // the packed frames' bytes, checked
  if (!frames_file.empty()) {
    std::error_code ec;
    if (!fs::exists(frames_file, ec))
      throw InputError((a.frames.empty() ? a.report + ": particle_frames: " : std::string("--frames: ")) +
                       "'" + frames_file + "' is not found");
    frames = ReadFile(frames_file);
    scene::DecodeParticleFrames(frames, frames_file);
  }
  const ViewFolder written = WriteViewFolder(out, bundle, data, frames);
  std::printf("pourplan view: wrote %s (open %s in a browser)\n", out.string().c_str(),
              (out / "index.html").string().c_str());
  std::printf("  %d bodies, %d pose samples, %d stream arcs%s, %.1f MB\n", written.bodies, written.samples,
              written.streams, frames.empty() ? ", no particle frames" : ", particle frames packed",
              written.bytes / 1e6);
  if (a.serve) {
    InstallInterruptHandler();
    Serve(out, a.port);
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void RegisterView(CLI::App& app, Action* action) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Write a plan (and its validation) as a web viewer folder that opens from disk (docs/viewer.md)");
  cmd->add_option("plan", args->plan, "Plan file (JSON, pourplan.plan/1)")->required();
  cmd->add_option("report", args->report,
                  "Validation report (JSON, pourplan.validation/1) to show beside it");
  cmd->add_option("-o,--output", args->out, "Folder to write (default: PLAN's name with _view, beside it)");
  cmd->add_option("--scene", args->scene, "Scene file (default: the one the plan names)");
  cmd->add_option("--frames", args->frames,
                  "Packed particle frames (pourplan.frames/1; default: the report's particle_frames)");
  cmd->add_flag("--serve", args->serve, "Serve the folder on 127.0.0.1 until Ctrl-C");
  cmd->add_option("--port", args->port, "Port for --serve")->capture_default_str();
  cmd->callback([action, args] { *action = [args] { return RunView(*args); }; });
}

}  // namespace pourplan::apps
