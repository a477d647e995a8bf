#include "core/stop_request.hpp"

#include <atomic>
#include <csignal>

#include <signal.h>

namespace gmaponet::core {

namespace {

// Lock-free, so reading and writing it from a signal handler is safe.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void onStopSignal(int signal) {
  g_signal.store(signal);
}

}  // namespace

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = &onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal has the default action: the process ends
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() {
  return g_signal.load() != 0;
}
int stopSignal() {
  return g_signal.load();
}
void requestStop(int signal) {
  g_signal.store(signal);
}
void clearStopRequest() {
  g_signal.store(0);
}

const char* stopSignalName() {
  switch (g_signal.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case 0:
      return "none";
    default:
      return "another signal";
  }
}

int stoppedExitCode() {
  return 128 + g_signal.load();
}

}  // namespace gmaponet::core
