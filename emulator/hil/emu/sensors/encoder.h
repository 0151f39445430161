#pragma once
// An incremental motor encoder read as an absolute 64-bit count (no wrap):
// counts = round((theta + e(theta)) / 2 pi * CPR), theta = N phi + offset the disc angle,
// e(theta) the disc's errors: the interpolation error of the read head, periodic in the
// line (signal) period, and the disc's eccentricity, once per motor revolution. Both are
// at the motor, so the joint sees them divided by the gear ratio. Zero amplitudes leave
// the counts exactly those of an ideal disc.
#include <cmath>
#include <cstdint>

namespace hil::emu {

struct EncoderParams {
  uint64_t counts_per_rev = 1u << 20;
  double gear_ratio = 100.0;
  double offset_rad = 0.0;  // motor-shaft angle of the encoder zero (as built)
  //! Signal periods (disc lines) per motor revolution; the interpolator splits each.
  uint64_t lines_per_rev = 0;
  //! rad at the motor: amplitude of the interpolation error's 1st and 2nd harmonic of
  //! the line period (offset and gain mismatch of the sin/cos signals, their phase error).
  double interpolation_rad[2] = {0.0, 0.0};
  //! rad at the motor: amplitude of the once-per-revolution error of an eccentric disc.
  double eccentricity_rad = 0.0;
  //! rad: phases of the 1st and 2nd interpolation harmonic and of the eccentricity (as built).
  double interpolation_phase_rad[2] = {0.0, 0.0};
  double eccentricity_phase_rad = 0.0;
};

class Encoder {
 public:
  explicit Encoder(const EncoderParams& p)
      : p_(p),
        ideal_(p.eccentricity_rad == 0.0 &&
               (p.lines_per_rev == 0 ||
                (p.interpolation_rad[0] == 0.0 && p.interpolation_rad[1] == 0.0))) {}
  const EncoderParams& params() const { return p_; }

  // rad at the motor: what the disc adds to the true disc angle `theta` (rad).
  double discError(double theta) const {
    if (ideal_) return 0.0;
    double e = p_.eccentricity_rad * std::sin(theta + p_.eccentricity_phase_rad);
    const double lines = static_cast<double>(p_.lines_per_rev);
    for (int h = 0; h < 2 && p_.lines_per_rev > 0; ++h) {
      e += p_.interpolation_rad[h] *
           std::sin(static_cast<double>(h + 1) * lines * theta + p_.interpolation_phase_rad[h]);
    }
    return e;
  }

  // phi: motor angle divided by the gear ratio (joint units).
  int64_t counts(double phi) const {
    double motor = p_.gear_ratio * phi + p_.offset_rad;
    if (!ideal_) motor += discError(motor);
    return static_cast<int64_t>(
        std::llround(motor / (2.0 * M_PI) * static_cast<double>(p_.counts_per_rev)));
  }

 private:
  EncoderParams p_;
  bool ideal_;
};

}  // namespace hil::emu
