#pragma once
// What hil-emulator and hil-bridge answer alike on the session channel: the status the
// drive server and the session channel know (lease, their counters and typed errors), and
// the event log (`hilctl watch` follows it). On the loop thread, like the server's state.
#include "hil/drive/drive_server.h"
#include "hil/drive/event_log.h"
#include "hil/session/session_channel.h"
#include "hil/session/session_types.h"

namespace hil::session {

// Fills the lease, the malformed messages, the dropped feedback and the typed errors (drive
// and session), the requests dropped; leaves the rest of `status` as it is.
void fillServerStatus(const drive::DriveServer& server, const SessionCounters& session,
                      DaemonStatus& status);
// The events after `after_sequence`, with the newest number.
EventPage serveEvents(const drive::EventLog& log, uint64_t after_sequence);

}  // namespace hil::session
