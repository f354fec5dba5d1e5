// Subcommands whose modules are not built yet: each answers --help and says so plainly.

#include <cstdio>
#include <string>

#include "commands.h"

namespace pourplan::apps {
namespace {

void AddPending(CLI::App& app, Action* action, const char* name, const char* description,
                const char* what_is_missing) {
  CLI::App* sub = app.add_subcommand(name, std::string(description) + " [not built yet]");
  sub->allow_extras();
  sub->callback([action, name, what_is_missing] {
    *action = [name, what_is_missing] {
      std::fprintf(stderr, "pourplan %s: not built yet: %s\n", name, what_is_missing);
      return static_cast<int>(kExitNotBuilt);
    };
  });
}

}  // namespace

void RegisterPending(CLI::App& app, Action* action) {
  AddPending(app, action, "bench", "Run the benchmarks and save their JSON",
             "use the google-benchmark programs in bench/ for now: 'make bench' (docs/roadmap.md)");
}

}  // namespace pourplan::apps
