#pragma once
// The subcommands of the pourplan CLI. Each Register* adds one subcommand to `app` and sets
// `*action` when it is chosen; main() runs the action and turns exceptions into exit codes.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

namespace pourplan::apps {

/// Exit codes of the CLI (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,   ///< a numerical outcome the user asked about failed (e.g. no convergence)
  kExitBadInput = 2,  ///< bad input: a file, key, value or option
  kExitInterrupted = 130,
};

using Action = std::function<int()>;

/// A numerical failure a command cannot go past (a simulation that blew up, in a batch):
/// main() prints its one line and exits kExitFailure.
class RunFailure : public std::runtime_error {
 public:
  explicit RunFailure(const std::string& message) : std::runtime_error(message) {}
};

void RegisterTables(CLI::App& app, Action* action);
void RegisterDemo(CLI::App& app, Action* action);
void RegisterRobot(CLI::App& app, Action* action);
void RegisterSimulate(CLI::App& app, Action* action);
void RegisterPlan(CLI::App& app, Action* action);
void RegisterValidate(CLI::App& app, Action* action);
void RegisterBench(CLI::App& app, Action* action);
void RegisterModel(CLI::App& app, Action* action);
void RegisterView(CLI::App& app, Action* action);
/// `command_line` is the whole command as typed (recorded in model files).
void RegisterIdentify(CLI::App& app, Action* action, const std::string* command_line);

/// True when a and b both exist and are the same file (an output must not be an input).
inline bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) &&
         std::filesystem::equivalent(a, b, ec);
}

}  // namespace pourplan::apps
