#pragma once
// What hil-bridge does in a period, apart from waiting for it: the drive messages in, one
// period of the drives, the feedback out, session requests in the period's slack, a
// change of the fault word posted and the event log printed. The loop (bridge_loop.cpp)
// owns the clock and the sockets; this allocates nothing once warm
// (tests/bridge/test_bridge_no_allocation.cpp).
#include <cstdint>
#include <cstdio>

#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_server.h"
#include "hil/drive/event_log.h"
#include "hil/session/session_channel.h"

namespace hil::bridge {

class BridgeCycle {
 public:
  //! Prints the event log to `log` (stderr in hil-bridge).
  BridgeCycle(drive::DriveServer& server, HardwareDrive& drive, session::SessionChannel& session,
              drive::EventLog& events, std::FILE* log)
      : server_(server), drive_(drive), session_(session), events_(events), log_(log) {}

  //! Realtime: one period; session requests are served until `slack_end_ns` (monotonic).
  void period(int64_t slack_end_ns);
  //! After a period or a lockstep wait: a change of the fault word is an event; what was
  //! posted is printed.
  void logEvents();

 private:
  drive::DriveServer& server_;
  HardwareDrive& drive_;
  session::SessionChannel& session_;
  drive::EventLog& events_;
  std::FILE* log_;
  uint32_t fault_word_ = 0;
};

}  // namespace hil::bridge
