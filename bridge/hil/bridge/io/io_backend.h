#pragma once
// The I/O of a drive interface built from a DAQ board, per joint: an analog output
// (the amplifier's ±10 V torque command), an encoder counter, a digital output for the
// amplifier's enable and one for the holding brake; and one digital input, the e-stop
// chain. The Comedi back end (ComediBackend) drives a real board; the fake back end
// (FakeBackend) a simple plant for tests. Every call is a status, never an exception:
// they run in the cyclic path. What to write when is HardwareDrive's business, and so
// is the order of the safe state (SafeState below).
#include <array>
#include <cstdint>
#include <string>

#include "hil/wire/frames.h"

namespace hil::bridge {

//! What one period reads.
struct IoInputs {
  std::array<int64_t, kMaxJoints> counts{};   //!< encoder counts at the motor from the joint's
                                              //!< zero, signed by direction
  std::array<int64_t, kMaxJoints> counter{};  //!< the counter as it reads (widened, signed),
                                              //!< before the zero and the direction
  bool estop_pressed = false;                 //!< the e-stop chain is open
};

class IoBackend {
 public:
  virtual ~IoBackend() = default;
  //! What the controller talks to, for the handshake ("comedi /dev/comedi0 (ni_pcie_6259)").
  virtual std::string describe() const = 0;
  virtual int jointCount() const = 0;

  //! Samples every encoder and the e-stop input. False on an I/O error (lastError says).
  virtual bool readInputs(IoInputs& in) = 0;
  //! The amplifier's torque command of `joint` [V], already within its range.
  virtual bool writeVoltage(int joint, double volts) = 0;
  //! The amplifier's enable line of `joint`.
  virtual bool writeEnable(int joint, bool on) = 0;
  //! The holding brake of `joint`: engaged (true) or released.
  virtual bool writeBrake(int joint, bool engaged) = 0;
  //! The last I/O error, NUL-terminated (empty when none).
  virtual const char* lastError() const = 0;
};

// The safe state, in the order that takes torque away first: every output to 0 V, then
// every enable off, then every brake on. Each write is tried even after one fails.
// Returns false if any failed.
inline bool writeSafeState(IoBackend& io) {
  bool ok = true;
  const int n = io.jointCount();
  for (int j = 0; j < n; ++j) ok = io.writeVoltage(j, 0.0) && ok;
  for (int j = 0; j < n; ++j) ok = io.writeEnable(j, false) && ok;
  for (int j = 0; j < n; ++j) ok = io.writeBrake(j, true) && ok;
  return ok;
}

}  // namespace hil::bridge
