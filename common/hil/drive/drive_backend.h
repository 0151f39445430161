#pragma once
// What a drive server serves: a drive interface that runs one control period at a time.
// The emulator's plant (hil::emu::EmulatorCore) is one, the bridge's hardware drive
// (hil::bridge::HardwareDrive over a DAQ board) another. The server (DriveServer) owns
// the protocol around it: lease, handshake, error replies; the back end owns what a
// drive owns: the sequence check and command validation, the watchdog and its reaction,
// the latched fault word and its reset.
#include <cstdint>
#include <span>
#include <string>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::drive {

class DriveBackend {
 public:
  virtual ~DriveBackend() = default;

  //! What the Hello is answered with (the joints, the sensors, who serves them).
  virtual HandshakeInfo handshake() const = 0;
  //! Lockstep: a valid command advances one period; realtime: periods pass on a clock.
  virtual TimingMode timingMode() const = 0;
  //! Periods run since the last reset (for event records).
  virtual uint64_t periodCount() const = 0;

  //! Checks a command before anything of it reaches the drives: joint count, finite
  //! setpoints within range, a sequence number newer than the last one.
  virtual bool validate(const DriveCommandFrame& command, WireError& error) const = 0;
  //! Takes a validated command for the coming period.
  virtual void accept(const DriveCommandFrame& command) = 0;
  //! A rejected command in lockstep: a period without a valid command, for the watchdog.
  virtual void countRejected() = 0;
  //! One control period; returns its feedback.
  virtual const DriveFeedbackFrame& advance() = 0;
  //! The feedback of the last period, as the controller gets it.
  virtual const DriveFeedbackFrame& feedback() const = 0;
  //! A new controller session: drives off, sequence numbering starts again; latched
  //! faults stay.
  virtual void beginSession() = 0;
  //! True once after a period in which the drive interface restarted: the lease ends.
  virtual bool takeRestart() = 0;
  //! True once after the period in which the watchdog tripped: the lease ends.
  virtual bool takeWatchdogTrip() = 0;
};

//! What a server tells observers about the drive channel (telemetry, recordings).
enum class DriveEventKind { kHello = 1, kGoodbye = 2, kRejected = 3, kWatchdog = 4, kRestart = 5 };

class DriveObserver {
 public:
  virtual ~DriveObserver() = default;
  //! A lease event or a rejected command (`error` and the raw message for kRejected).
  virtual void onDrive(DriveEventKind kind, const std::string& client, const WireError* error,
                       std::span<const uint8_t> raw) = 0;
  //! After every period the server ran, once its feedback was sent.
  virtual void onPeriod() = 0;
};

}  // namespace hil::drive
