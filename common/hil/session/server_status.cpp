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

void serveEvents(const drive::EventLog& log, const v3::EventsRequest& request,
                 v3::EventsReply& out) {
  std::array<drive::NumberedEvent, drive::EventLog::kHistory> held;
  const size_t n = log.since(request.after_sequence(), held);
  std::array<char, 192> text{};
  for (size_t i = 0; i < n; ++i) {
    drive::formatEvent(held[i].record, text);
    auto* e = out.add_events();
    e->set_sequence(held[i].sequence);
    e->set_step(held[i].record.step);
    e->set_text(text.data());
  }
  out.set_last_sequence(log.lastSequence());
}

}  // namespace hil::session
