#pragma once
#include <atomic>
#include <cstdint>

namespace hil::emu {

// What the daemon's clock loop counts, for the status reply.
struct DaemonStats {
  uint64_t late_periods = 0;              // realtime: periods that started after the next deadline
  std::atomic<uint64_t> auth_refused{0};  // by the ZAP handler's thread
};

}  // namespace hil::emu
