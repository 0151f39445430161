#pragma once
// The SDK's errors, a hierarchy to catch by kind (libfranka's franka::Exception): every
// failure of the connection, the protocol, the lease, a command or the control loop is
// one of these, with its data. By the time one reaches the caller of Robot::control or
// Robot::step, the drives are disabled and the lease is released.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace hil_arm {

//! Every error of the SDK.
class Exception : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! No drive interface to talk to, or the connection to it failed.
class NetworkException : public Exception {
 public:
  using Exception::Exception;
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
  using NetworkException::NetworkException;
};

//! The server ended the connection (it exited, was killed, or restarted its drives).
class ConnectionClosed : public NetworkException {
 public:
  using NetworkException::NetworkException;
};

//! The endpoint speaks something else.
class ProtocolException : public Exception {
 public:
  using Exception::Exception;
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
      : Exception(message), holder_(std::move(holder)) {}
  //! The holder's name, as it gave it in its Hello.
  const std::string& holder() const { return holder_; }

 private:
  std::string holder_;
};

//! The drive interface refused a command (a typed error of docs/PROTOCOL.md).
class CommandRefused : public Exception {
 public:
  CommandRefused(const std::string& message, int code, std::string code_name)
      : Exception(message), code_(code), code_name_(std::move(code_name)) {}
  int code() const { return code_; }                          //!< hil.v3.ErrorCode
  const std::string& codeName() const { return code_name_; }  //!< "out-of-range", ...

 private:
  int code_;
  std::string code_name_;
};

//! The control loop stopped: a latched fault, or a limit of the controller's own.
class ControlException : public Exception {
 public:
  using Exception::Exception;
};

//! The drive interface latched a fault (watchdog, drive fault, e-stop).
class DriveFault : public ControlException {
 public:
  DriveFault(const std::string& message, uint32_t fault_word)
      : ControlException(message), fault_word_(fault_word) {}
  uint32_t faultWord() const { return fault_word_; }  //!< fault_bit

 private:
  uint32_t fault_word_;
};

//! A stop signal (SIGINT, SIGTERM) ended the loop.
class Interrupted : public Exception {
 public:
  Interrupted(const std::string& message, int signal) : Exception(message), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

}  // namespace hil_arm
