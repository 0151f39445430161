#pragma once
#include <cstdint>

namespace hil::emu {

// What the daemon's clock loop counts, for the status reply.
struct DaemonStats {
  uint64_t late_periods = 0;  // realtime: periods that started after the next deadline
};

}  // namespace hil::emu
