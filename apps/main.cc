// pourplan: plan robot pours and check them with a liquid simulation.
// The only place that parses argv and catches exceptions (STYLE.md, error tier 2).

#include <cstdio>
#include <exception>
#include <string>

#include "commands.h"
#include "pourplan/common/error.h"

int main(int argc, char** argv) {
  using namespace pourplan::apps;
  CLI::App app{
      "pourplan: plans how a robot arm pours liquid from a held cup into a target, "
      "and checks each plan with a 3D liquid simulation.",
      "pourplan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pourplan 0.1.0");
  Action action;
  RegisterTables(app, &action);
  RegisterDemo(app, &action);
  RegisterRobot(app, &action);
  RegisterSimulate(app, &action);
  RegisterPlan(app, &action);
  RegisterValidate(app, &action);
  RegisterBench(app, &action);
  std::string command_line = "pourplan";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool plain = !arg.empty() && arg.find_first_of(" \t\"'\\$") == std::string::npos;
    command_line += " " + (plain ? arg : "'" + arg + "'");
  }
  RegisterIdentify(app, &action, &command_line);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pourplan: error: %s (see --help)\n", e.what());
    return kExitBadInput;
  }
  if (!action) {
    std::fprintf(stderr, "pourplan: error: no subcommand action (see --help)\n");
    return kExitBadInput;
  }
  try {
    return action();
  } catch (const pourplan::InputError& e) {
    std::fprintf(stderr, "pourplan: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const pourplan::apps::RunFailure& e) {
    std::fprintf(stderr, "pourplan: %s\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pourplan: internal error: %s\n", e.what());
    return kExitFailure;
  }
}
