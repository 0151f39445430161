#pragma once
// A servo drive in torque mode, as on the DOB-DPF testbed: the analog command of
// +-10 V becomes a motor torque linear in the rated torque. The analog input is
// sampled by a DAC of finite resolution and has an offset and gain error; a disabled
// or faulted drive produces no torque.
#include <cmath>
#include <cstdint>

#include "hil/wire/frames.h"

namespace hil::emu {

struct DriveParams {
  double rated_torque = 1.0;    // N m at the motor shaft for +voltage_limit
  double voltage_limit = 10.0;  // V, the analog range
  int dac_bits = 16;            // over the full range -limit..+limit; 0 = ideal
  double offset_v = 0.0;        // analog offset (as built)
  double gain = 1.0;            // gain error (as built)
};

struct DriveOutput {
  double torque = 0.0;
  uint32_t status = 0;  // status_bit::kSaturated etc.
};

class Drive {
 public:
  explicit Drive(const DriveParams& p) : p_(p) {}
  const DriveParams& params() const { return p_; }

  // `enabled` false: no torque, whatever the voltage.
  DriveOutput torque(double voltage, bool enabled) const {
    DriveOutput out;
    if (!enabled) return out;
    out.status |= status_bit::kEnabled;
    double v = voltage + p_.offset_v;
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
