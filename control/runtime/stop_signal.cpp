#include "control/runtime/stop_signal.hpp"

#include <signal.h>

namespace forcebot::runtime {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the signal handler stores into them");
extern "C" void ForcebotRuntimeStopSignal(int sig) {
  g_signal.store(sig, std::memory_order_relaxed);
  g_stop.store(true, std::memory_order_relaxed);
}
}  // namespace

const std::atomic<bool>* InstallStopSignalHandlers() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = ForcebotRuntimeStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return &g_stop;
}

int StopSignalNumber() { return g_signal.load(std::memory_order_relaxed); }

}  // namespace forcebot::runtime
