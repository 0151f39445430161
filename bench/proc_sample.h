#pragma once
// What /proc says of a process: resident and peak memory, descriptors, threads.
#include <sys/types.h>

namespace hil::bench {

struct ProcSample {
  long rss_kb = -1, hwm_kb = -1;  // VmRSS, VmHWM
  int fds = -1, threads = -1;     // entries of /proc/PID/fd, Threads
};

// -1 fields for a process that is gone.
ProcSample sampleProcess(pid_t pid);

}  // namespace hil::bench
