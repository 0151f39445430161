#pragma once
// A servo drive in torque mode. Analog, as on the DOB-DPF testbed: the command of
// +-10 V becomes a motor torque linear in the rated torque; the input is sampled by a DAC
// of finite resolution and has an offset and gain error. Digital, as the ABDOB paper's
// CAN actuators: the command is a torque in per mille of the rated torque (CiA 402's
// target torque, an integer: that is its resolution), limited at max_torque_permille,
// with the gain error of the drive's current loop and no analog offset. A disabled or
// faulted drive produces no torque.
#include <cmath>
#include <cstdint>

#include "hil/wire/frames.h"

namespace hil::emu {

struct DriveParams {
  CommandInterface interface = CommandInterface::kAnalogVoltage;
  double rated_torque = 1.0;       // N m at the motor shaft for +voltage_limit or 1000 per mille
  double voltage_limit = 10.0;     // V, the analog range
  int max_torque_permille = 1000;  // digital: the drive's limit (CiA 402's 0x6072)
  int dac_bits = 16;               // over the full range -limit..+limit; 0 = ideal
  double offset_v = 0.0;           // analog offset (as built)
  double gain = 1.0;               // gain error (as built)
};

struct DriveOutput {
  double torque = 0.0;
  uint32_t status = 0;  // status_bit::kSaturated etc.
};

class Drive {
 public:
  explicit Drive(const DriveParams& p) : p_(p) {}
  const DriveParams& params() const { return p_; }

  // `setpoint` in the interface's unit (V or per mille); `enabled` false: no torque.
  DriveOutput torque(double setpoint, bool enabled) const {
    DriveOutput out;
    if (!enabled) return out;
    out.status |= status_bit::kEnabled;
    if (p_.interface == CommandInterface::kDigitalTorque) {
      const double limit = p_.max_torque_permille;
      double t = std::round(setpoint);  // an integer on the wire; a held value stays one
      if (t > limit || t < -limit) {
        out.status |= status_bit::kSaturated;
        t = std::fmax(-limit, std::fmin(limit, t));
      }
      out.torque = p_.gain * t / 1000.0 * p_.rated_torque;
      return out;
    }
    double v = setpoint + p_.offset_v;
    if (v > p_.voltage_limit || v < -p_.voltage_limit) {
      out.status |= status_bit::kSaturated;
      v = std::fmax(-p_.voltage_limit, std::fmin(p_.voltage_limit, v));
    }
    if (p_.dac_bits > 0) {
      const double lsb = 2.0 * p_.voltage_limit / std::ldexp(1.0, p_.dac_bits);
      v = std::round(v / lsb) * lsb;
    }
    out.torque = p_.gain * v / p_.voltage_limit * p_.rated_torque;
    return out;
  }

 private:
  DriveParams p_;
};

}  // namespace hil::emu
