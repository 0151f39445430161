#include "hil/drive/shm_ring.h"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <ctime>

#include "hil/drive/loop_clock.h"

namespace hil::drive {
namespace {

// Not FUTEX_PRIVATE_FLAG: the word is shared between processes.
void futexWake(std::atomic<uint32_t>& word) {
  (void)::syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAKE, 1, nullptr, nullptr,
                  0);
}

void futexWait(std::atomic<uint32_t>& word, uint32_t expected, int64_t timeout_ns) {
  const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
                    static_cast<long>(timeout_ns % 1'000'000'000)};
  (void)::syscall(SYS_futex, reinterpret_cast<uint32_t*>(&word), FUTEX_WAIT, expected, &ts, nullptr,
                  0);
}

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

}  // namespace

void shmWrite(ShmRing& ring, std::span<const uint8_t> bytes) {
  const uint64_t n = ring.published.load(std::memory_order_relaxed) + 1;  // the only writer
  ShmSlot& slot = ring.slots[n % kShmRingSlots];
  const size_t size = std::min(bytes.size(), kShmMaxMessage);
  slot.sequence.store(0, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);  // the 0 before the bytes
  std::memcpy(slot.bytes, bytes.data(), size);
  slot.size = static_cast<uint32_t>(size);
  slot.sequence.store(n, std::memory_order_release);
  ring.published.store(n, std::memory_order_release);
  // seq_cst store and load against the reader's seq_cst increment and load: either it
  // sees the new count before sleeping, or this sees it waiting.
  ring.futex_word.store(static_cast<uint32_t>(n), std::memory_order_seq_cst);
  if (ring.waiters.load(std::memory_order_seq_cst) != 0) futexWake(ring.futex_word);
}

long shmRead(const ShmRing& ring, ShmCursor& cursor, std::span<uint8_t> out, bool newest) {
  // Bounded: a peer that scribbles on the segment costs a few retries, never a hang.
  for (int attempt = 0; attempt < 16; ++attempt) {
    const uint64_t w = ring.published.load(std::memory_order_acquire);
    if (w <= cursor.last) return -1;
    // Lapped: the oldest slot left may be rewritten now; take the one after it.
    const uint64_t oldest = w >= kShmRingSlots ? w - kShmRingSlots + 2 : 1;
    const uint64_t want = newest ? w : std::max(cursor.last + 1, oldest);
    const ShmSlot& slot = ring.slots[want % kShmRingSlots];
    if (slot.sequence.load(std::memory_order_acquire) != want) continue;
    const size_t size = std::min<size_t>({slot.size, kShmMaxMessage, out.size()});
    std::memcpy(out.data(), slot.bytes, size);
    std::atomic_thread_fence(std::memory_order_acquire);  // the bytes before the check
    if (slot.sequence.load(std::memory_order_relaxed) != want) continue;
    cursor.skipped += want - cursor.last - 1;
    cursor.last = want;
    return static_cast<long>(size);
  }
  return -1;
}

bool shmWait(ShmRing& ring, const ShmCursor& cursor, int64_t deadline_ns, int64_t spin_ns) {
  auto ready = [&] { return ring.published.load(std::memory_order_acquire) > cursor.last; };
  if (ready()) return true;
  if (spin_ns > 0) {
    const int64_t spin_end = std::min(deadline_ns, monotonicNs() + spin_ns);
    do {
      for (int i = 0; i < 64; ++i) {
        if (ready()) return true;
        cpuRelax();
      }
    } while (monotonicNs() < spin_end);
  }
  ring.waiters.fetch_add(1, std::memory_order_seq_cst);
  for (int64_t now = monotonicNs(); !ready() && now < deadline_ns; now = monotonicNs()) {
    futexWait(ring.futex_word, static_cast<uint32_t>(cursor.last), deadline_ns - now);
  }
  ring.waiters.fetch_sub(1, std::memory_order_seq_cst);
  return ready();
}

}  // namespace hil::drive
