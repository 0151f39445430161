#pragma once
// The reply to a Hello as every drive link reads it (ZeroMQ or shm://): the handshake,
// its protocol version checked, or the refusal, thrown as the SDK's typed error
// (hil_arm/errors.h); and the retry of a LEASE_HELD refusal.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

#include "hil/wire/drive_codec.h"
#include "hil/wire/frames.h"
#include "hil_arm/errors.h"

namespace hil::sdk {

//! Decodes `bytes` into `handshake` (`feedback` is scratch); throws LeaseHeld,
//! IncompatibleVersion, WrongChannel or CommandRefused on a refusal, ProtocolException on
//! another message.
const HandshakeInfo& readHandshakeReply(DriveCodec& codec, const uint8_t* bytes, size_t size,
                                        HandshakeInfo& handshake, DriveFeedbackFrame& feedback);

//! A drive server's typed error as the SDK's exception (`what` says what was refused).
[[noreturn]] void throwRefusal(const WireError& error, const std::string& what);

//! `hello` (one attempt, within the time it is given) until it is not refused LEASE_HELD
//! or `timeout` has passed: a new controller's Hello can overtake the previous holder's
//! Goodbye (another connection), and a holder that died frees the lease within a second.
//! Tries every 20 ms while 70 ms are left; the last refusal is thrown (also when a later
//! try found no answer in what was left).
template <typename Hello>
HandshakeInfo helloRetryingLease(std::chrono::milliseconds timeout, Hello hello) {
  using std::chrono::milliseconds;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::optional<hil_arm::LeaseHeld> refused;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
    try {
      return hello(std::max(left, milliseconds(0)));
    } catch (const hil_arm::LeaseHeld& e) {
      refused = e;
    } catch (...) {
      if (refused) throw *refused;
      throw;
    }
    if (std::chrono::steady_clock::now() + milliseconds(70) >= deadline) throw *refused;
    std::this_thread::sleep_for(milliseconds(20));
  }
}

}  // namespace hil::sdk
