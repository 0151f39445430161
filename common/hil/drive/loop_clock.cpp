#include "hil/drive/loop_clock.h"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace hil::drive {

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

bool sleepUntil(int64_t t_ns, const std::atomic<bool>* stop) {
  timespec ts{};
  ts.tv_sec = t_ns / 1'000'000'000;
  ts.tv_nsec = t_ns % 1'000'000'000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) return false;
  }
  return true;
}

bool raiseLoopPriority(const char* program, int priority) {
  bool ok = true;
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    std::fprintf(stderr,
                 "%s: SCHED_FIFO not available (%s), running at normal priority: other "
                 "processes can delay periods\n",
                 program, std::strerror(errno));
    ok = false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "%s: mlockall failed (%s), pages may fault in the loop\n", program,
                 std::strerror(errno));
    ok = false;
  }
  return ok;
}

}  // namespace hil::drive
