#pragma once
// The fake back end: a simple plant behind the IoBackend interface, for hil-bridge's
// own loop and safety tests and for running a controller without a board. Per joint a
// rigid load (the configured inertia, rotor included, on the link side) with viscous
// damping, driven by rated_torque × V / voltage_limit while enabled and
// held by its brake when that is engaged; encoder counts from the motor angle. Every
// write is traced with the period it happened in, so that tests check what reached the
// outputs and in which order. The e-stop input is a switch the test presses.
#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/io_backend.h"

namespace hil::bridge {

//! One output write, as the fake saw it.
struct FakeWrite {
  enum class Kind : uint8_t { kVoltage, kEnable, kBrake };
  uint64_t period = 0;  //!< readInputs calls before it: the period it belongs to
  Kind kind = Kind::kVoltage;
  int joint = 0;
  double value = 0.0;  //!< volts, or 1/0 for enable on / brake engaged
};

class FakeBackend : public IoBackend {
 public:
  static constexpr size_t kTraceCapacity = 1 << 16;  // the newest writes kept

  FakeBackend(const BridgeConfig& config);

  std::string describe() const override { return "fake plant"; }
  int jointCount() const override { return static_cast<int>(joints_.size()); }
  //! Steps the plant by one control period under the outputs written, then samples it.
  bool readInputs(IoInputs& in) override;
  bool writeVoltage(int joint, double volts) override;
  bool writeEnable(int joint, bool on) override;
  bool writeBrake(int joint, bool engaged) override;
  const char* lastError() const override { return ""; }

  //! The e-stop chain opened (true) or closed again; from any thread.
  void pressEstop(bool pressed) { estop_.store(pressed); }
  //! Periods run (readInputs calls); from any thread.
  uint64_t period() const { return period_.load(); }
  //! The newest writes, oldest first (only while the loop is not running, or from its
  //! thread).
  std::vector<FakeWrite> trace() const;
  //! The joint's angle [rad] and velocity [rad/s], link side.
  double jointAngle(int joint) const;
  double jointVelocity(int joint) const;

 private:
  struct Joint {
    double inertia_kgm2 = 0.0;  // at the motor shaft
    double damping = 0.0;       // at the motor shaft [N m s/rad]
    double torque_per_v = 0.0;  // motor torque per volt
    double gear_ratio = 1.0;
    double counts_per_rad = 0.0;
    double phi = 0.0, phid = 0.0;  // motor angle [rad], velocity [rad/s]
    double volts = 0.0;
    bool enabled = false, braked = true;
  };
  void record(FakeWrite::Kind kind, int joint, double value);

  std::vector<Joint> joints_;
  double period_s_;
  std::atomic<bool> estop_{false};
  std::atomic<uint64_t> period_{0};
  std::vector<FakeWrite> trace_;  // a ring of kTraceCapacity
  uint64_t writes_ = 0;
};

}  // namespace hil::bridge
