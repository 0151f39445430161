#include "hil_arm/stop_signals.h"

#include <signal.h>

#include <atomic>
#include <mutex>

namespace hil_arm {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler stores without a lock");

void onStopSignal(int signal) {
  g_stop_signal.store(signal, std::memory_order_relaxed);
}

// The handlers before the first StopSignals, restored after the last.
std::mutex g_mutex;
int g_holders = 0;
struct sigaction g_previous[2];
constexpr int kSignals[2] = {SIGINT, SIGTERM};

}  // namespace

StopSignals::StopSignals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_holders++ > 0) return;
  g_stop_signal.store(0, std::memory_order_relaxed);
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a wait the signal interrupts ends at once
  for (int k = 0; k < 2; ++k) sigaction(kSignals[k], &action, &g_previous[k]);
}

StopSignals::~StopSignals() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_holders > 0) return;
  for (int k = 0; k < 2; ++k) sigaction(kSignals[k], &g_previous[k], nullptr);
  g_stop_signal.store(0, std::memory_order_relaxed);  // no stop is asked for while none holds
}

int StopSignals::received() {
  return g_stop_signal.load(std::memory_order_relaxed);
}

}  // namespace hil_arm
