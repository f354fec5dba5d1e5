#include "interrupt.h"

#include <unistd.h>
#include <csignal>
#include <cstdlib>

namespace pourplan::apps {
namespace {

std::atomic<bool> g_interrupted{false};

void OnSigint(int) {
  if (g_interrupted.exchange(true)) _exit(130);
  static const char kMessage[] =
      "\npourplan: interrupted, finishing the current step (Ctrl-C again to quit now)\n";
  (void)!write(2, kMessage, sizeof(kMessage) - 1);
}

}  // namespace

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = OnSigint;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

bool Interrupted() {
  return g_interrupted.load();
}

}  // namespace pourplan::apps
