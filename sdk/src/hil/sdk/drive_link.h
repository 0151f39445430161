#pragma once
// The SDK's view of a drive interface: the emulator's ZeroMQ drive channel
// (ZmqDriveLink), a hardware bridge behind the same protocol, or a fake in tests. Every
// wait has a timeout.
#include <chrono>
#include <string>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::sdk {

enum class ReceiveStatus { kFeedback, kTimeout, kError };

class DriveLink {
 public:
  virtual ~DriveLink() = default;
  // Hello -> Handshake; throws the SDK's typed errors (hil_arm/errors.h) on a refusal
  // or a timeout.
  virtual HandshakeInfo connect(const std::string& client_name,
                                std::chrono::milliseconds timeout) = 0;
  // The next feedback frame (the newest, if several are waiting).
  virtual ReceiveStatus receive(DriveFeedbackFrame& feedback, WireError& error,
                                std::chrono::milliseconds timeout) = 0;
  virtual bool send(const DriveCommandFrame& command) = 0;
  // Ends the lease at once (the drive interface turns the drives off).
  virtual void goodbye() = 0;
};

}  // namespace hil::sdk
