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
  RegisterView(app, &action);
  RegisterBench(app, &action);
  RegisterModel(app, &action);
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
    // A word where a subcommand was expected is named, with the subcommands there are
    // (CLI11 only says that one is required).
    const CLI::App* at = &app;
    std::string path = "pourplan";
    for (int i = 1; i < argc; ++i) {
      const std::string word = argv[i];
      if (word.empty() || word[0] == '-') break;
      const auto subs = at->get_subcommands([](const CLI::App*) { return true; });
      if (subs.empty()) break;
      const CLI::App* next = nullptr;
      for (const CLI::App* sub : subs)
        if (sub->get_name() == word) next = sub;
      if (next == nullptr) {
        if (at->get_require_subcommand_min() == 0) break;
        std::string names;
        for (const CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
        std::fprintf(stderr, "pourplan: error: %s: unknown command '%s', expected one of: %s (see --help)\n",
                     path.c_str(), word.c_str(), names.c_str());
        return kExitBadInput;
      }
      at = next;
      path += " " + word;
    }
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
