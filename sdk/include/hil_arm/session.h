#pragma once
// Scripting a running daemon from C++ (the session channel, docs/PROTOCOL.md): its status,
// a reset, a payload, a force at the flange, a fault schedule, a recording, its events.
// Every call has a timeout; a refusal is hil_arm::CommandRefused with the daemon's code
// and text, no answer a NetworkException.
#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "hil_arm/errors.h"
#include "hil_arm/session_types.h"

namespace hil_arm {

class Session {
 public:
  //! A client of the session endpoint `endpoint` (hil-emulator's --session, or
  //! hil-bridge's); CURVE with both key files (hilctl keygen), as for Robot.
  explicit Session(const std::string& endpoint,
                   std::chrono::milliseconds timeout = std::chrono::milliseconds(3000),
                   const std::string& curve_key_file = {}, const std::string& server_key_file = {});
  ~Session();
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;

  Status status();
  //! The testbed anew at `q` [rad] (empty: the configured home); the angles it rests at.
  std::vector<double> reset(const std::vector<double>& q = {});
  //! A payload at the flange [kg] (0 removes it); the mass attached.
  double setPayload(double mass_kg);
  //! A constant force at the flange in the base frame [N], for `duration_s` (0: until
  //! replaced); the emulator time it starts at [ns].
  int64_t setForce(const Eigen::Vector3d& force_n, double duration_s = 0.0);
  //! force_n * sin(2 pi f t) at the flange [N], [Hz].
  int64_t setSinusoidalForce(const Eigen::Vector3d& force_n, double frequency_hz,
                             double duration_s = 0.0);
  void clearForce();
  //! A fault schedule from a YAML file on this machine (docs/CONFIG.md, "Faults"), sent
  //! to the daemon; replaces the one before. The number of faults scheduled.
  uint32_t setFaults(const std::string& schedule_yaml);
  void clearFaults();
  //! Records every period to `path` on the daemon's machine until stopRecording().
  RecordingState startRecording(const std::string& path);
  RecordingState stopRecording();
  //! The daemon's events after `after_sequence` (the last 64 it holds).
  EventPage events(uint64_t after_sequence = 0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil_arm
