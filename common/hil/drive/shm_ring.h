#pragma once
// One direction of a co-located drive connection: a short ring of message slots in a
// shared-memory segment, one writer and one reader. The writer never waits: it overwrites
// the oldest slot, so a peer that does not read costs nothing and holds nothing back, and
// the reader, finding the writer ahead by more than the ring, jumps to what is left (the
// gap shows in the sequence and is counted). Four slots, not one, so that a reply pair
// (handshake then first feedback; a disabling command then Goodbye) arrives whole.
//
// Each slot is a seqlock (its sequence is 0 while written); the ring's published count is
// also the futex word a sleeping reader waits on, and the writer calls FUTEX_WAKE only
// when a reader says it sleeps (waiters), so a spinning reader costs the writer nothing.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

namespace hil::drive {

inline constexpr uint32_t kShmRingSlots = 4;
inline constexpr size_t kShmMaxMessage = 64 * 1024 - 64;  // as the ZeroMQ drive limit

struct ShmSlot {
  std::atomic<uint64_t> sequence;  // 0: being written
  uint32_t size;
  uint8_t bytes[kShmMaxMessage];
};

struct ShmRing {
  alignas(64) std::atomic<uint64_t> published;  // messages written so far
  std::atomic<uint32_t> futex_word;             // low 32 bits of published
  std::atomic<uint32_t> waiters;                // readers asleep on futex_word
  std::atomic<int32_t> writer_cpu;              // where the writer ran at its last write
  alignas(64) ShmSlot slots[kShmRingSlots];
};

//! Where a reader stands in a ring: the last sequence taken and the messages it missed.
struct ShmCursor {
  uint64_t last = 0;
  uint64_t skipped = 0;
};

//! How a reader waits before it sleeps on the futex: a spin of `spin_ns` (0: none). While
//! the writer was last seen on the reader's CPU (the scheduler puts a woken task beside
//! its waker, and the two then take turns on one core while the other idles) the spinner
//! yields, and after a few such turns, if `moves_off`, moves itself once to another CPU of
//! its affinity set (the set itself is left as it was). One side only moves (the client):
//! the writer's CPU a reader sees is the one of its last write, so two movers would follow
//! each other. The counters say how often.
struct ShmSpinner {
  int64_t spin_ns = 0;
  bool moves_off = false;
  uint64_t yields = 0;  // yields in which the writer's message came: it shares the CPU
  uint64_t moves = 0;   // times it moved itself off the writer's CPU
  uint32_t turns = 0;   // such yields in a row (since a move, or a message spun for)
  int64_t last_move_ns = 0;
};

//! Writes one message (at most kShmMaxMessage bytes) and wakes a sleeping reader.
void shmWrite(ShmRing& ring, std::span<const uint8_t> bytes);
//! Copies the next message (the newest with `newest`) into `out`; its size, or -1 when
//! none is new.
long shmRead(const ShmRing& ring, ShmCursor& cursor, std::span<uint8_t> out, bool newest);
//! Waits until the ring holds a message past `cursor` or `deadline_ns` (monotonicNs)
//! passes: first as `spinner` says, then asleep on the futex. True when one came.
bool shmWait(ShmRing& ring, const ShmCursor& cursor, int64_t deadline_ns, ShmSpinner& spinner);

}  // namespace hil::drive
