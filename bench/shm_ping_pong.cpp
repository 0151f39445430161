#include "shm_ping_pong.h"

#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_segment.h"

namespace hil::bench {
namespace {

constexpr int64_t kWaitNs = 2'000'000'000;

// The echo: answers every request with `reply_bytes`; an empty request ends it.
[[noreturn]] void echo(drive::ShmSegment& seg, size_t reply_bytes, int64_t spin_ns) {
  std::vector<uint8_t> in(drive::kShmMaxMessage), reply(reply_bytes, 'r');
  drive::ShmCursor cursor;
  drive::ShmSpinner spinner{spin_ns};
  for (;;) {
    if (!drive::shmWait(seg.to_server, cursor, drive::monotonicNs() + kWaitNs, spinner)) _exit(1);
    if (drive::shmRead(seg.to_server, cursor, in, false) == 0) _exit(0);
    drive::shmWrite(seg.to_client, reply);
  }
}

}  // namespace

LoopFigures shmPingPong(size_t request_bytes, size_t reply_bytes, int n, int64_t spin_ns) {
  drive::ShmMapping map = drive::ShmMapping::create();
  drive::ShmSegment& seg = *map.get();
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("shm ping-pong: fork failed");
  if (child == 0) echo(seg, reply_bytes, spin_ns);
  std::vector<uint8_t> req(request_bytes, 'q'), in(drive::kShmMaxMessage);
  drive::ShmCursor cursor;
  drive::ShmSpinner spinner{spin_ns, true};  // the client's, as ShmDriveLink's
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  auto roundTrip = [&] {
    drive::shmWrite(seg.to_server, req);
    while (drive::shmRead(seg.to_client, cursor, in, false) < 0) {
      if (!drive::shmWait(seg.to_client, cursor, drive::monotonicNs() + kWaitNs, spinner)) {
        throw std::runtime_error("shm ping-pong: the echo did not answer");
      }
    }
  };
  for (int i = 0; i < 200; ++i) roundTrip();  // warm-up
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    const auto a = Clock::now();
    roundTrip();
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  drive::shmWrite(seg.to_server, {});
  int status = 0;
  ::waitpid(child, &status, 0);
  return {n / total, percentiles(rtt)};
}

}  // namespace hil::bench
