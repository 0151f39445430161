#include "hil/ctl/run/stop_signal.h"

#include <signal.h>

#include <atomic>

namespace hil::ctl {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler stores without a lock");

void onStopSignal(int signal) {
  g_stop_signal.store(signal, std::memory_order_relaxed);
}

}  // namespace

void installStopSignals() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (const int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

int stopSignal() {
  return g_stop_signal.load(std::memory_order_relaxed);
}

}  // namespace hil::ctl
