#pragma once
// A drive server's event log (hil-emulator, hil-bridge): one stderr line per lease, watchdog, fault
// and scenario event. The clock loop posts fixed-size records (no allocation, no I/O); `flush`,
// called after the cycle, prints them, at most `lines_per_s` lines per kind and second, and one
// "(k more suppressed)" line for the rest once the second is over. The last kHistory events
// stay numbered for the session channel (`hilctl watch` follows them), suppressed or not.
#include <array>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string_view>

namespace hil::drive {

enum class EventKind : uint8_t {
  kLeaseGranted,
  kLeaseReleased,  // Goodbye, or the peer went away
  kLeaseExpired,   // taken over after the holder's silence
  kWatchdog,
  kFaultLatched,
  kFaultReset,
  kScenario,   // reset or loaded
  kRestart,    // emulator.restart fault
  kRecording,  // a recording stopped by itself (a write the disk refused, its size limit)
  kCount
};

//! One event as posted; `text` is cut at its capacity.
struct EventRecord {
  EventKind kind = EventKind::kScenario;
  uint64_t step = 0;            //!< the emulator's period count when it happened
  uint32_t word = 0;            //!< fault events: the fault word
  std::array<char, 96> text{};  //!< a controller's name or a path, NUL-terminated
};

//! An event as the session channel returns it: numbered in the order posted, from 1.
struct NumberedEvent {
  uint64_t sequence = 0;
  EventRecord record;
};

class EventLog {
 public:
  static constexpr size_t kHistory = 64;

  // `program` starts every line ("hil-emulator", "hil-bridge").
  explicit EventLog(int lines_per_s = 5, const char* program = "hil-emulator")
      : lines_per_s_(lines_per_s), program_(program) {}

  // From the clock loop: copies into the ring; when it is full the record is counted
  // as suppressed.
  void post(EventKind kind, uint64_t step, std::string_view text = {}, uint32_t word = 0);
  // Prints what was posted, rate-limited by `now_ns` (a monotonic clock). Returns the
  // lines written.
  int flush(std::FILE* out, int64_t now_ns);
  bool pending() const { return count_ > 0; }
  //! The events held that came after `after_sequence`, oldest first, as many as fit in
  //! `out`; returns how many were written.
  size_t since(uint64_t after_sequence, std::span<NumberedEvent> out) const;
  //! The number of the last event posted (0: none yet).
  uint64_t lastSequence() const { return posted_; }

 private:
  void print(std::FILE* out, const EventRecord& r);
  int reportSuppressed(std::FILE* out, int64_t now_ns);

  static constexpr size_t kCapacity = 64;
  std::array<EventRecord, kCapacity> ring_{};
  size_t head_ = 0, count_ = 0;
  int lines_per_s_;
  const char* program_;
  int64_t window_start_ns_ = 0;
  std::array<int, static_cast<size_t>(EventKind::kCount)> printed_{};
  std::array<uint64_t, static_cast<size_t>(EventKind::kCount)> suppressed_{};
  std::array<EventRecord, kHistory> history_{};  // event n at (n - 1) % kHistory
  uint64_t posted_ = 0;
};

// The event a kind is printed as ("lease granted", ...).
const char* eventName(EventKind kind);
// The event as its line says it, without the program ("lease granted: controller 'x'
// (step 3)"), cut to fit `out` and NUL-terminated.
void formatEvent(const EventRecord& record, std::span<char> out);

}  // namespace hil::drive
