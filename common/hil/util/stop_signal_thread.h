#pragma once

#include <atomic>

namespace hil {

// SIGINT and SIGTERM taken by one thread of their own (sigwait), which sets `stop`.
// Call first in main, before any thread starts: the others inherit the blocked mask, so
// no serving thread sees EINTR (poll, epoll and timed waits are not restarted even with
// SA_RESTART, and libzmq reports the interruption as an error of the call it was in).
void stopOnSignalsInOneThread(std::atomic<bool>& stop);

}  // namespace hil
