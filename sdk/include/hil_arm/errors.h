#pragma once
// The SDK's errors, a hierarchy to catch by kind (libfranka's franka::Exception): every
// failure of the connection, the protocol, the lease, a command or the control loop is
// one of these, with its data (reason(): a StopKind and that kind's data, for a caller
// that handles stops in one place). By the time one reaches the caller of Robot::control
// or Robot::step, the drives are disabled and the lease is released.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace hil_arm {

//! What stopped a control loop (or refused its setup): the kind to branch on, not the
//! message. hil-controller's own stops (a supervisor limit, a law that never got ready, a
//! log that could not be written) are of the same kinds.
enum class StopKind {
  kOther,             //!< anything else (a torque that is not finite, a stopped robot)
  kNetwork,           //!< no server, the connection failed, no handshake
  kFeedbackLost,      //!< no feedback within the timeout in the cycle
  kConnectionClosed,  //!< the server ended the connection
  kProtocol,          //!< another protocol version or channel
  kLeaseHeld,         //!< another controller holds the drives
  kCommandRefused,    //!< a typed refusal of the drive interface: `code`
  kDriveFault,        //!< a latched fault: `fault_word`
  kLimit,             //!< a limit of the controller's own: `joint`
  kNotReady,          //!< the law was not ready to start
  kOutputLost,        //!< the log could not be written
  kInterrupted,       //!< a stop signal: `signal`
};

//! A stop's kind with its data (the fields of other kinds are 0).
struct StopReason {
  StopKind kind = StopKind::kOther;
  uint32_t fault_word = 0;  //!< kDriveFault: fault_bit
  int code = 0;             //!< kCommandRefused: hil.v3.ErrorCode
  int joint = 0;            //!< kLimit: 1-based
  int signal = 0;           //!< kInterrupted: SIGINT, SIGTERM
};

//! Every error of the SDK, with its reason().
class Exception : public std::runtime_error {
 public:
  explicit Exception(const std::string& message, StopReason reason = {})
      : std::runtime_error(message), reason_(reason) {}
  const StopReason& reason() const { return reason_; }

 private:
  StopReason reason_;
};

//! No drive interface to talk to, or the connection to it failed.
class NetworkException : public Exception {
 public:
  explicit NetworkException(const std::string& message, StopKind kind = StopKind::kNetwork)
      : Exception(message, {.kind = kind}) {}
};

//! No handshake within the timeout (the text says why, when it is known: CURVE).
class HandshakeTimeout : public NetworkException {
 public:
  using NetworkException::NetworkException;
};

//! The server requires CURVE, or did not accept this client's key.
class CurveRefused : public NetworkException {
 public:
  using NetworkException::NetworkException;
};

//! No feedback within the timeout during the cycle.
class FeedbackLost : public NetworkException {
 public:
  explicit FeedbackLost(const std::string& message)
      : NetworkException(message, StopKind::kFeedbackLost) {}
};

//! The server ended the connection (it exited, was killed, or restarted its drives).
class ConnectionClosed : public NetworkException {
 public:
  explicit ConnectionClosed(const std::string& message)
      : NetworkException(message, StopKind::kConnectionClosed) {}
};

//! The endpoint speaks something else.
class ProtocolException : public Exception {
 public:
  explicit ProtocolException(const std::string& message)
      : Exception(message, {.kind = StopKind::kProtocol}) {}
};

//! Another version of the drive protocol.
class IncompatibleVersion : public ProtocolException {
 public:
  using ProtocolException::ProtocolException;
};

//! A session endpoint, or another channel: not a drive endpoint.
class WrongChannel : public ProtocolException {
 public:
  using ProtocolException::ProtocolException;
};

//! Another controller holds the drives.
class LeaseHeld : public Exception {
 public:
  LeaseHeld(const std::string& message, std::string holder)
      : Exception(message, {.kind = StopKind::kLeaseHeld}), holder_(std::move(holder)) {}
  //! The holder's name, as it gave it in its Hello.
  const std::string& holder() const { return holder_; }

 private:
  std::string holder_;
};

//! The drive interface refused a command (a typed error of docs/PROTOCOL.md).
class CommandRefused : public Exception {
 public:
  CommandRefused(const std::string& message, int code, std::string code_name)
      : Exception(message, {.kind = StopKind::kCommandRefused, .code = code}),
        code_name_(std::move(code_name)) {}
  int code() const { return reason().code; }                  //!< hil.v3.ErrorCode
  const std::string& codeName() const { return code_name_; }  //!< "out-of-range", ...

 private:
  std::string code_name_;
};

//! The control loop stopped: a latched fault, or a limit of the controller's own.
class ControlException : public Exception {
 public:
  ControlException(const std::string& message, StopReason reason) : Exception(message, reason) {}
};

//! The drive interface latched a fault (watchdog, drive fault, e-stop).
class DriveFault : public ControlException {
 public:
  DriveFault(const std::string& message, uint32_t fault_word)
      : ControlException(message, {.kind = StopKind::kDriveFault, .fault_word = fault_word}) {}
  uint32_t faultWord() const { return reason().fault_word; }  //!< fault_bit
};

//! A stop signal (SIGINT, SIGTERM) ended the loop.
class Interrupted : public Exception {
 public:
  Interrupted(const std::string& message, int signal)
      : Exception(message, {.kind = StopKind::kInterrupted, .signal = signal}) {}
  int signal() const { return reason().signal; }
};

}  // namespace hil_arm
