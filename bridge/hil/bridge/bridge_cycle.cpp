#include "hil/bridge/bridge_cycle.h"

#include "hil/drive/loop_clock.h"

namespace hil::bridge {

void BridgeCycle::period(int64_t slack_end_ns) {
  server_.drain();
  drive_.advance();
  server_.publishFeedback();
  // Session requests in what is left of the period: the next deadline is the drives'.
  while (drive::monotonicNs() < slack_end_ns && session_.serveWaiting()) {
  }
  logEvents();
}

void BridgeCycle::logEvents() {
  const uint32_t word = drive_.faultWord();
  if (word != fault_word_) {
    const auto kind = (word & ~fault_word_) != 0 ? drive::EventKind::kFaultLatched
                                                 : drive::EventKind::kFaultReset;
    events_.post(kind, drive_.periodCount(), {}, word);
    fault_word_ = word;
  }
  if (events_.pending()) events_.flush(log_, drive::monotonicNs());
}

}  // namespace hil::bridge
