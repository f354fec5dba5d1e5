#pragma once
// The folder `pourplan view` writes (the viewer's bundle, data/view.js, data/frames.js) and the
// files `--serve` answers with.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

// The source tree's viewer/dist, set by apps/CMakeLists.txt.
#ifndef POURPLAN_VIEWER_DIR
#define POURPLAN_VIEWER_DIR "viewer/dist"
#endif

namespace pourplan::apps {

/// What a written folder holds.
struct ViewFolder {
  int bodies = 0, samples = 0, streams = 0;
  std::size_t bytes = 0;  ///< all files written
};

/// The viewer's bundle folder: $POURPLAN_VIEWER_DIR, else `compiled` (the source tree's
/// viewer/dist). Throws RunFailure naming it and how to build it when index.html or viewer.js
/// is missing.
std::filesystem::path ViewerBundleDir(const char* compiled);

/// Before any work: `out` is new or a folder, its index.html (if any) one pourplan view wrote,
/// and none of `inputs` is among the files it would write. Throws InputError.
void CheckViewFolder(const std::filesystem::path& out, const std::vector<std::string>& inputs);

/// Copies the bundle into `out` and writes data/view.js (window.POURPLAN_VIEW = DATA) and,
/// when `frames` is not empty, data/frames.js (window.POURPLAN_FRAMES = "BASE64 of the
/// pourplan.frames/1 bytes"); a data/frames.js left from an earlier view is removed otherwise.
ViewFolder WriteViewFolder(const std::filesystem::path& out, const std::filesystem::path& bundle,
                           const nlohmann::ordered_json& data, const std::string& frames);

/// Standard base64 (RFC 4648, with padding).
std::string Base64(std::string_view bytes);

/// The whole HTTP/1.0 response to `request` for files under `root`: 200 with the file for a
/// GET of an existing file ("/" is index.html), 404 for anything else under root, 400 for a
/// malformed request or a path that leaves root, 405 for other methods.
std::string HttpResponse(const std::filesystem::path& root, const std::string& request);

}  // namespace pourplan::apps
