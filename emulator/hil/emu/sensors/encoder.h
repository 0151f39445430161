#pragma once
// An incremental motor encoder read as an absolute 64-bit count (no wrap):
// counts = round((theta_motor + offset) / 2 pi * CPR), theta_motor = N phi.
#include <cmath>
#include <cstdint>

namespace hil::emu {

struct EncoderParams {
  uint64_t counts_per_rev = 1u << 20;
  double gear_ratio = 100.0;
  double offset_rad = 0.0;  // motor-shaft angle of the encoder zero (as built)
};

class Encoder {
 public:
  explicit Encoder(const EncoderParams& p) : p_(p) {}
  const EncoderParams& params() const { return p_; }

  // phi: motor angle divided by the gear ratio (joint units).
  int64_t counts(double phi) const {
    const double motor = p_.gear_ratio * phi + p_.offset_rad;
    return static_cast<int64_t>(
        std::llround(motor / (2.0 * M_PI) * static_cast<double>(p_.counts_per_rev)));
  }

 private:
  EncoderParams p_;
};

}  // namespace hil::emu
