#pragma once
// The reply to a Hello as every drive link reads it (ZeroMQ or shm://): the handshake,
// its protocol version checked, or the refusal, thrown with its code and message.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "hil/wire/drive_codec.h"
#include "hil/wire/frames.h"

namespace hil::ctl {

//! The drive server refused the Hello with a typed error.
class HelloRefused : public std::runtime_error {
 public:
  HelloRefused(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

//! Decodes `bytes` into `handshake` (`feedback` is scratch); throws HelloRefused on a
//! refusal, std::runtime_error on another message or another protocol version.
const HandshakeInfo& readHandshakeReply(DriveCodec& codec, const uint8_t* bytes, size_t size,
                                        HandshakeInfo& handshake, DriveFeedbackFrame& feedback);

//! `hello` (one attempt, within the time it is given) until it is not refused LEASE_HELD
//! or `timeout` has passed: a new controller's Hello can overtake the previous holder's
//! Goodbye (another connection), and a holder that died frees the lease within a second.
//! Tries every 20 ms while 50 ms are left; the last refusal is thrown (also when a later
//! try found no answer in what was left).
template <typename Hello>
HandshakeInfo helloRetryingLease(std::chrono::milliseconds timeout, Hello hello) {
  using std::chrono::milliseconds;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::optional<HelloRefused> refused;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<milliseconds>(deadline - std::chrono::steady_clock::now());
    try {
      return hello(std::max(left, milliseconds(0)));
    } catch (const HelloRefused& e) {
      if (e.code() != ErrorCode::kLeaseHeld) throw;
      refused = e;
    } catch (...) {
      if (refused) throw *refused;
      throw;
    }
    if (std::chrono::steady_clock::now() + milliseconds(70) >= deadline) throw *refused;
    std::this_thread::sleep_for(milliseconds(20));
  }
}

}  // namespace hil::ctl
