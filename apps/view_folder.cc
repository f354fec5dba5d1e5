#include "view_folder.h"

#include <cctype>
#include <cstdlib>

#include "commands.h"
#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"

namespace pourplan::apps {
namespace {
namespace fs = std::filesystem;

// Every index.html the viewer's bundle holds carries this line (viewer/src/index.html).
constexpr std::string_view kMarker = "<meta name=\"generator\" content=\"pourplan view\">";
constexpr const char* kFramesPrefix = "window.POURPLAN_FRAMES = \"";

const char* ContentType(const fs::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".png") return "image/png";
  if (e == ".json") return "application/json";
  return "application/octet-stream";
}

std::string Status(int code, const char* reason, const std::string& body, const char* type = "text/plain") {
  return "HTTP/1.0 " + std::to_string(code) + " " + reason + "\r\nContent-Type: " + type +
         "\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" + body;
}

}  // namespace

fs::path ViewerBundleDir(const char* compiled) {
  const char* env = std::getenv("POURPLAN_VIEWER_DIR");
  const fs::path dir = env != nullptr && *env != '\0' ? fs::path(env) : fs::path(compiled);
  std::error_code ec;
  for (const char* f : {"index.html", "viewer.js"})
    if (!fs::is_regular_file(dir / f, ec))
      throw RunFailure("pourplan view: the web viewer is not built: " + (dir / f).string() +
                       " is missing (make viewer, or npm ci && npm run build in viewer/)");
  return dir;
}

void CheckViewFolder(const fs::path& out, const std::vector<std::string>& inputs) {
  CheckOutputDirectory(out, "-o", {"index.html", "viewer.js", "viewer.css"});
  std::error_code ec;
  if (fs::exists(out / "index.html", ec) && ReadFile(out / "index.html").find(kMarker) == std::string::npos)
    throw InputError("-o " + out.string() + ": expected a new folder or one pourplan view wrote, found " +
                     (out / "index.html").string() + " that is not a pourplan viewer page");
  if (fs::exists(out / "data", ec)) CheckOutputDirectory(out / "data", "-o", {"view.js", "frames.js"});
  for (const std::string& in : inputs) {
    if (in.empty()) continue;
    for (const fs::path& f : {out / "index.html", out / "viewer.js", out / "viewer.css",
                              out / "data" / "view.js", out / "data" / "frames.js"})
      if (SameFile(in, f))
        throw InputError("-o " + out.string() +
                         ": expected a folder for the viewer, found that it would overwrite " + in +
                         ", an input of this run");
  }
}

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

ViewFolder WriteViewFolder(const fs::path& out, const fs::path& bundle, const nlohmann::ordered_json& data,
                           const std::string& frames) {
  ViewFolder w;
  EnsureDirectory(out / "data");
  std::error_code ec;
  for (const char* f : {"index.html", "viewer.js", "viewer.css"}) {
    if (!fs::is_regular_file(bundle / f, ec)) continue;
    const std::string content = ReadFile(bundle / f);
    WriteFileAtomically(out / f, content);
    w.bytes += content.size();
  }
  nlohmann::ordered_json d = data;
  d["frames_script"] =
      frames.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json("data/frames.js");
  const std::string view = "window.POURPLAN_VIEW = " + d.dump() + ";\n";
  WriteFileAtomically(out / "data" / "view.js", view);
  w.bytes += view.size();
  const fs::path frames_js = out / "data" / "frames.js";
  if (!frames.empty()) {
    const std::string js = kFramesPrefix + Base64(frames) + "\";\n";
    WriteFileAtomically(frames_js, js);
    w.bytes += js.size();
  } else if (fs::is_regular_file(frames_js, ec) && ReadFile(frames_js).rfind(kFramesPrefix, 0) == 0) {
    fs::remove(frames_js, ec);
  }
  w.bodies = static_cast<int>(data["bodies"].size());
  w.samples = static_cast<int>(data["times_s"].size());
  w.streams = static_cast<int>(data["plan"]["streams"].size());
  return w;
}

std::string HttpResponse(const fs::path& root, const std::string& request) {
  const std::size_t line_end = request.find("\r\n");
  const std::string line = request.substr(0, line_end);
  const std::size_t sp1 = line.find(' '), sp2 = line.find(' ', sp1 == std::string::npos ? 0 : sp1 + 1);
  if (line_end == std::string::npos || sp1 == std::string::npos || sp2 == std::string::npos)
    return Status(400, "Bad Request", "malformed request\n");
  if (line.substr(0, sp1) != "GET") return Status(405, "Method Not Allowed", "only GET is served\n");
  std::string target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  target = target.substr(0, target.find_first_of("?#"));
  std::string path;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] == '%' && i + 2 < target.size() &&
        std::isxdigit(static_cast<unsigned char>(target[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(target[i + 2]))) {
      path.push_back(static_cast<char>(std::stoi(target.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      path.push_back(target[i]);
    }
  }
  if (path.empty() || path[0] != '/' || path.find('\0') != std::string::npos)
    return Status(400, "Bad Request", "malformed path\n");
  if (path == "/") path = "/index.html";
  const fs::path rel = fs::path(path.substr(1)).lexically_normal();
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..")
    return Status(400, "Bad Request", "path outside the folder\n");
  std::error_code ec;
  const fs::path file = root / rel;
  if (!fs::is_regular_file(file, ec) || fs::is_symlink(file, ec))
    return Status(404, "Not Found", "not found\n");
  std::string body;
  try {
    body = ReadFile(file);
  } catch (const InputError&) {
    return Status(404, "Not Found", "not found\n");
  }
  return Status(200, "OK", body, ContentType(file));
}

}  // namespace pourplan::apps
