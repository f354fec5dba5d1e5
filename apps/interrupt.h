#pragma once
// Ctrl-C for long runs: the first SIGINT sets a flag the run loop checks, so the run stops
// cleanly with what it wrote intact; a second one ends the process at once.

#include <atomic>

namespace pourplan::apps {

/// Installs the SIGINT handler (idempotent).
void InstallInterruptHandler();
/// True once Ctrl-C was pressed.
bool Interrupted();

}  // namespace pourplan::apps
