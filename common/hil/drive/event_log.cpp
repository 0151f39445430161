#include "hil/drive/event_log.h"

#include <algorithm>
#include <cstring>

namespace hil::drive {
namespace {
constexpr int64_t kWindowNs = 1'000'000'000;
constexpr size_t kindIndex(EventKind kind) {
  return static_cast<size_t>(kind);
}
}  // namespace

const char* eventName(EventKind kind) {
  switch (kind) {
    case EventKind::kLeaseGranted:
      return "lease granted";
    case EventKind::kLeaseReleased:
      return "lease released";
    case EventKind::kLeaseExpired:
      return "lease expired";
    case EventKind::kWatchdog:
      return "watchdog tripped";
    case EventKind::kFaultLatched:
      return "fault latched";
    case EventKind::kFaultReset:
      return "fault reset";
    case EventKind::kScenario:
      return "scenario";
    case EventKind::kRestart:
      return "restart";
    case EventKind::kRecording:
      return "recording stopped";
    case EventKind::kCount:
      break;
  }
  return "event";
}

void EventLog::post(EventKind kind, uint64_t step, std::string_view text, uint32_t word) {
  EventRecord& h = history_[posted_ % kHistory];
  h.kind = kind;
  h.step = step;
  h.word = word;
  const size_t n = std::min(text.size(), h.text.size() - 1);
  if (n > 0) std::memcpy(h.text.data(), text.data(), n);  // an empty view may hold no pointer
  h.text[n] = '\0';
  ++posted_;
  if (count_ == kCapacity) {
    ++suppressed_[kindIndex(kind)];
    return;
  }
  ring_[(head_ + count_) % kCapacity] = h;
  ++count_;
}

size_t EventLog::since(uint64_t after_sequence, std::span<NumberedEvent> out) const {
  const uint64_t oldest = posted_ > kHistory ? posted_ - kHistory + 1 : 1;
  size_t written = 0;
  for (uint64_t n = std::max(after_sequence + 1, oldest); n <= posted_ && written < out.size();
       ++n) {
    out[written++] = {n, history_[(n - 1) % kHistory]};
  }
  return written;
}

void formatEvent(const EventRecord& r, std::span<char> out) {
  const auto steps = static_cast<unsigned long long>(r.step);
  switch (r.kind) {
    case EventKind::kFaultLatched:
    case EventKind::kFaultReset:
      std::snprintf(out.data(), out.size(), "%s: fault word 0x%08x (step %llu)", eventName(r.kind),
                    r.word, steps);
      return;
    case EventKind::kScenario:
      std::snprintf(out.data(), out.size(), "scenario %s (step %llu)", r.text.data(), steps);
      return;
    case EventKind::kRecording:
      std::snprintf(out.data(), out.size(), "recording stopped: %s (step %llu)", r.text.data(),
                    steps);
      return;
    default:
      std::snprintf(out.data(), out.size(), "%s: controller '%s' (step %llu)", eventName(r.kind),
                    r.text.data(), steps);
      return;
  }
}

void EventLog::print(std::FILE* out, const EventRecord& r) {
  std::array<char, 192> line{};
  formatEvent(r, line);
  std::fprintf(out, "%s: %s\n", program_, line.data());
}

// At the end of a window, one line per kind that lost lines in it.
int EventLog::reportSuppressed(std::FILE* out, int64_t now_ns) {
  if (now_ns - window_start_ns_ < kWindowNs) return 0;
  int lines = 0;
  for (size_t k = 0; k < suppressed_.size(); ++k) {
    if (suppressed_[k] == 0) continue;
    std::fprintf(out, "%s: (%llu more '%s' lines suppressed)\n", program_,
                 static_cast<unsigned long long>(suppressed_[k]),
                 eventName(static_cast<EventKind>(k)));
    ++lines;
  }
  suppressed_.fill(0);
  printed_.fill(0);
  window_start_ns_ = now_ns;
  return lines;
}

int EventLog::flush(std::FILE* out, int64_t now_ns) {
  int lines = reportSuppressed(out, now_ns);
  for (; count_ > 0; --count_, head_ = (head_ + 1) % kCapacity) {
    const EventRecord& r = ring_[head_];
    int& printed = printed_[kindIndex(r.kind)];
    if (printed >= lines_per_s_) {
      ++suppressed_[kindIndex(r.kind)];
      continue;
    }
    print(out, r);
    ++printed;
    ++lines;
  }
  if (lines > 0) std::fflush(out);
  return lines;
}

}  // namespace hil::drive
