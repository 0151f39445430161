#pragma once
// The bare limit of the co-located transport: one round trip through a shared segment's
// two rings (ShmRing, futex wake-ups, optional spin) between this process and a forked
// echo, with the drive messages' sizes. No sockets, codecs or plant.
#include <cstddef>
#include <cstdint>

#include "bench_support.h"

namespace hil::bench {

LoopFigures shmPingPong(size_t request_bytes, size_t reply_bytes, int n, int64_t spin_ns);

}  // namespace hil::bench
