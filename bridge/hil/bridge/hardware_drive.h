#pragma once
// The drive interface of real amplifiers behind a DAQ board, as a back end of the
// shared drive server: the sequence check and command validation (checkCommand), the
// watchdog (its only reaction on hardware: torque off), the latched fault word and its
// reset (FaultLatch), the e-stop input, and the outputs written through an IoBackend.
// Whenever the drives must not produce torque — no controller, a disabled command, a
// latched fault, a watchdog trip, a pressed e-stop, an I/O error, shutdown — the
// outputs go to the safe state (writeSafeState: 0 V, enable off, brake on) before
// anything else happens in that period. While off, nothing more is written.
#include <array>
#include <cstdint>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/io_backend.h"
#include "hil/drive/drive_backend.h"
#include "hil/drive/drive_watchdog.h"
#include "hil/drive/fault_latch.h"
#include "hil/drive/success_window.h"

namespace hil::bridge {

struct HardwareCounters {
  uint64_t periods = 0;
  uint64_t commands_applied = 0;
  uint64_t commands_rejected = 0;
  uint64_t io_errors = 0;
  uint64_t safe_state_writes = 0;  //!< periods in which the safe state was written
  uint64_t missed_periods = 0;     //!< periods without a valid command while the drives were on
  uint64_t watchdog_trips = 0;
};

class HardwareDrive : public drive::DriveBackend {
 public:
  //! Writes the safe state at once: the drives start off.
  HardwareDrive(const BridgeConfig& config, IoBackend& io);
  //! Writes the safe state.
  ~HardwareDrive() override;

  HandshakeInfo handshake() const override;
  TimingMode timingMode() const override { return config_.timing_mode; }
  uint64_t periodCount() const override { return counters_.periods; }
  bool validate(const DriveCommandFrame& command, WireError& error) const override;
  void accept(const DriveCommandFrame& command) override;
  void countRejected() override;
  //! Reads the inputs, decides, writes the outputs, fills the feedback.
  const DriveFeedbackFrame& advance() override;
  const DriveFeedbackFrame& feedback() const override { return feedback_; }
  void beginSession() override;
  bool takeRestart() override { return false; }  // hardware does not restart under us
  bool takeWatchdogTrip() override { return watchdog_.takeTrip(); }

  //! Outputs to the safe state now (a signal, the end of the program).
  void safeState();
  bool enabled() const { return enabled_; }
  uint32_t faultWord() const { return latch_.word(); }
  const HardwareCounters& counters() const { return counters_; }
  //! Periods with a fresh command, of the last 100 (while a controller holds the lease).
  double commandSuccessRate() const { return success_.rate(); }

 private:
  void takeCommand(bool estop_pressed);
  void missPeriod();
  void writeOutputs();
  void measure(const IoInputs& in);

  const BridgeConfig& config_;
  IoBackend& io_;
  drive::FaultLatch latch_;
  drive::DriveWatchdog watchdog_;
  DriveCommandFrame command_;  // the one the drives follow
  bool fresh_ = false;         // one arrived for the coming period
  uint64_t last_sequence_ = 0;
  bool enabled_ = false;
  bool outputs_live_ = false;  // enables on, brakes released (not the safe state)
  bool io_fault_ = false;      // an I/O error latched a drive fault
  std::array<bool, kMaxJoints> saturated_{};
  IoInputs inputs_;
  DriveFeedbackFrame feedback_;
  HardwareCounters counters_;
  drive::SuccessWindow success_;
};

}  // namespace hil::bridge
