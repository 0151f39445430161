#include "hil/session/server_status.h"

#include <array>

namespace hil::session {

void fillServerStatus(const drive::DriveServer& server, const SessionCounters& session,
                      DaemonStatus& s) {
  s.controller_connected = server.connected();
  s.controller_name = server.controllerName();
  s.malformed_messages = session.malformed.load(std::memory_order_relaxed) + server.malformed();
  s.dropped_feedback = server.droppedReplies();
  for (size_t code = 0; code < kErrorCodeCount; ++code) {
    s.errors[code] =
        session.errors[code].load(std::memory_order_relaxed) + server.errorsSent()[code];
  }
  s.session_replies_dropped = session.replies_dropped.load(std::memory_order_relaxed);
}

EventPage serveEvents(const drive::EventLog& log, uint64_t after_sequence) {
  std::array<drive::NumberedEvent, drive::EventLog::kHistory> held;
  const size_t n = log.since(after_sequence, held);
  std::array<char, 192> text{};
  EventPage page;
  page.events.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    drive::formatEvent(held[i].record, text);
    page.events.push_back({held[i].sequence, held[i].record.step, text.data()});
  }
  page.last_sequence = log.lastSequence();
  return page;
}

}  // namespace hil::session
