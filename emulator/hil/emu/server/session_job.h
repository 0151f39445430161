#pragma once
// The emulator's share of one session request (the shared session channel carries the
// request and its reply): prepared (translated to plain types) on the session thread,
// used on the loop thread between periods, its reply finished on the session thread.
// The expensive parts (checking a 4 MB table, building a page of ground truth) stay off
// the loop.
#include <cstdint>
#include <vector>

#include "hil/emu/disturbances/wrench_profile.h"
#include "hil/emu/server/truth_history.h"
#include "hil/session/session_requests.h"
#include "hil/wire/error_code.h"

namespace hil::emu {

// Ground truth per reply: a page costs ~0.3 ms to build and ~250 KB on the wire (5
// joints); a client pages through the history with next_step and `more`.
inline constexpr uint32_t kMaxTruthSamplesPerReply = 2000;

struct SessionJob {
  // Prepared on the session thread: a wrench profile in plain form, or why it is refused.
  WrenchProfile wrench;
  WireError wrench_error;
  bool wrench_ok = false;
  // Filled on the loop thread: the ground-truth page, copied into the reply afterwards.
  std::vector<TruthSample> truth;
  int truth_joints = 0;

  SessionJob() { truth.reserve(kMaxTruthSamplesPerReply); }
  // Session thread, before the loop: clears the last request's share, translates a wrench.
  void prepare(const session::Request& request);
  // Session thread, after the loop: the ground-truth page's samples, from the loop's copy.
  void finish(session::Reply& reply) const;
};

}  // namespace hil::emu
