#include "hil/drive/shm_ring.h"

#include <linux/futex.h>
#include <sched.h>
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

// A spinning reader yields its CPU (a system call, ~1 us here) whenever the writer was
// last seen on the same CPU, and every kSpinYieldNs in any case (it may have moved there
// since): the writer runs at once rather than after the whole spin. Two tasks taking
// turns like this stay on one core while the other idles: each ran a moment ago, too
// recently for the load balancer to move it (it counts them cache-hot). So after
// kTurnsBeforeMove turns in a row the reader moves itself, once per kMoveEveryNs at most.
constexpr int64_t kSpinYieldNs = 10'000;
constexpr uint32_t kTurnsBeforeMove = 4;
constexpr int64_t kMoveEveryNs = 1'000'000;

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield" ::: "memory");
#endif
}

// Moves the calling thread to another CPU of its affinity set than `cpu`, then gives the
// set back: the thread stays where it was put until it sleeps. False when there is none.
bool moveOffCpu(int cpu) {
  cpu_set_t allowed;
  if (::sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  for (int k = 1; k < CPU_SETSIZE; ++k) {
    const int other = (cpu + k) % CPU_SETSIZE;
    if (!CPU_ISSET(other, &allowed)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(other, &one);
    if (::sched_setaffinity(0, sizeof one, &one) != 0) return false;
    (void)::sched_setaffinity(0, sizeof allowed, &allowed);
    return true;
  }
  return false;
}

// The writer's message came while the reader yielded: they share a CPU. After
// kTurnsBeforeMove such turns in a row the reader (if it may) moves off that CPU.
void tookTurn(int cpu, ShmSpinner& spinner) {
  ++spinner.yields;
  if (!spinner.moves_off || ++spinner.turns < kTurnsBeforeMove) return;
  const int64_t now = monotonicNs();
  if (now - spinner.last_move_ns < kMoveEveryNs) return;
  spinner.turns = 0;
  spinner.last_move_ns = now;
  if (moveOffCpu(cpu)) ++spinner.moves;
}

template <class Ready>
bool spin(const ShmRing& ring, Ready ready, int64_t spin_end, ShmSpinner& spinner) {
  int64_t next_yield = monotonicNs() + kSpinYieldNs;
  for (int64_t now = monotonicNs(); now < spin_end; now = monotonicNs()) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) {
        spinner.turns = 0;  // it came while we spun: the writer runs elsewhere
        return true;
      }
      cpuRelax();
    }
    const int cpu = ::sched_getcpu();
    if (cpu >= 0 && ring.writer_cpu.load(std::memory_order_relaxed) == cpu) {
      ::sched_yield();
      if (ready()) {
        tookTurn(cpu, spinner);
        return true;
      }
    } else if (now >= next_yield) {
      ::sched_yield();  // the writer may have moved here since it last wrote
      next_yield = now + kSpinYieldNs;
    }
  }
  return ready();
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
  ring.writer_cpu.store(::sched_getcpu(), std::memory_order_relaxed);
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

bool shmWait(ShmRing& ring, const ShmCursor& cursor, int64_t deadline_ns, ShmSpinner& spinner) {
  auto ready = [&] { return ring.published.load(std::memory_order_acquire) > cursor.last; };
  if (ready()) return true;
  if (spinner.spin_ns > 0 &&
      spin(ring, ready, std::min(deadline_ns, monotonicNs() + spinner.spin_ns), spinner)) {
    return true;
  }
  ring.waiters.fetch_add(1, std::memory_order_seq_cst);
  for (int64_t now = monotonicNs(); !ready() && now < deadline_ns; now = monotonicNs()) {
    futexWait(ring.futex_word, static_cast<uint32_t>(cursor.last), deadline_ns - now);
  }
  ring.waiters.fetch_sub(1, std::memory_order_seq_cst);
  return ready();
}

}  // namespace hil::drive
