#pragma once
// An external force at the flange as a function of emulator time: constant, sinusoid or
// square wave (the DOB-DPF paper's 20 N disturbances, Figs. 6-7), from a start time, for
// a duration or until replaced.
#include <array>
#include <cmath>
#include <cstdint>

namespace hil::emu {

struct WrenchProfile {
  enum class Shape { kNone, kConstant, kSinusoid, kSquare } shape = Shape::kNone;
  std::array<double, 3> force_n{};  // amplitude, robot base frame
  double frequency_hz = 0.0;
  int64_t start_ns = 0;
  int64_t duration_ns = 0;  // 0: until replaced

  std::array<double, 3> at(int64_t t_ns) const {
    if (shape == Shape::kNone || t_ns < start_ns) return {};
    if (duration_ns > 0 && t_ns >= start_ns + duration_ns) return {};
    double s = 1.0;
    const double phase = 2.0 * M_PI * frequency_hz * static_cast<double>(t_ns - start_ns) * 1e-9;
    if (shape == Shape::kSinusoid) s = std::sin(phase);
    if (shape == Shape::kSquare) s = std::sin(phase) >= 0.0 ? 1.0 : -1.0;
    return {s * force_n[0], s * force_n[1], s * force_n[2]};
  }
};

}  // namespace hil::emu
