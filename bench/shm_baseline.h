#pragma once
// The shm:// limit of the drive channel measured against the real daemon, as
// zmq_baseline.h does for ZeroMQ: the fastest a minimal lockstep client runs on the
// SDK's transport alone (hil::sdk::ShmDriveLink: the connect packet, the codec and the
// rings), with no Robot, no state and no law. The rings alone plus one plant period
// (shm_ping_pong.h) leave out the daemon's side of a cycle, which every client pays.
#include <string>

#include "bench_support.h"

namespace hil::bench {

// `n` lockstep cycles of disabled drives on the daemon at `drive` (shm://NAME); round
// trips are command to feedback.
LoopFigures minimalShmLoop(const std::string& drive, int n);

}  // namespace hil::bench
