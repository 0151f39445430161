#include "hil/util/stop_signal_thread.h"

#include <pthread.h>

#include <csignal>
#include <thread>

namespace hil {

void stopOnSignalsInOneThread(std::atomic<bool>& stop) {
  sigset_t stops;
  sigemptyset(&stops);
  sigaddset(&stops, SIGINT);
  sigaddset(&stops, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stops, nullptr);
  // Detached: it waits for as long as the process lives; a second Ctrl-C is one more stop.
  std::thread([&stop, stops] {
    for (;;) {
      int sig = 0;
      if (sigwait(&stops, &sig) == 0) stop.store(true);
    }
  }).detach();
}

}  // namespace hil
