#pragma once
// The bare ZeroMQ limit of the drive channel, measured against the real daemon: the
// fastest a minimal lockstep client runs, in C++ on libzmq directly and in Python on
// pyzmq; the limit is the better of the two. Lockstep means one command in flight: every
// feedback is the reply to the command just sent. A client that leaves the frame after
// the handshake unread reads the feedback of the command before instead, keeps two
// commands in flight, overlaps its work with the daemon's and runs ~1.6 times as fast
// on 2 cores: a different loop (one period more of feedback delay), not a faster
// client. Both clients here fail on it.
#include <algorithm>
#include <string>

#include "bench_support.h"

namespace hil::bench {

// C++: a DEALER with the drive channel's own socket options (hil::net::makeSocket,
// driveLimits), the codec, a send and a blocking receive with a timeout; `n` cycles of
// disabled drives. Round trips are command to feedback.
LoopFigures minimalZmqLoop(const std::string& drive, int n);

// Python: bench/zmq_baseline.py (pyzmq, the modules generated into build/python) for
// `n` cycles; 0 when it cannot run (no python3-zmq), with the reason on stderr.
double minimalPyzmqLoop(const std::string& drive, int n);

struct ZmqBaseline {
  LoopFigures cpp{};
  double py = 0;
  double limit() const { return std::max(cpp.cycles_per_s, py); }
};
// Both, one after the other, against the daemon on `drive`.
ZmqBaseline zmqBaseline(const std::string& drive, int n);

}  // namespace hil::bench
