#pragma once
// The clock of a drive server's realtime loop (hil-emulator, hil-bridge): the monotonic
// time, an absolute sleep to the next deadline, and the realtime scheduling the loop
// asks for when the system permits it.
#include <atomic>
#include <cstdint>

namespace hil::drive {

int64_t monotonicNs();
// Sleeps until `t_ns` on the monotonic clock. A signal ends the sleep early when it has
// set `stop` (then false); other interruptions sleep on.
bool sleepUntil(int64_t t_ns, const std::atomic<bool>* stop = nullptr);
// SCHED_FIFO at `priority` and mlockall. Each that is not permitted is one warning line
// on stderr, starting with `program`, saying what it costs. Returns whether both took.
bool raiseLoopPriority(const char* program, int priority = 80);

}  // namespace hil::drive
