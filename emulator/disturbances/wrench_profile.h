#pragma once
// An external force as a function of emulator time: constant, sinusoid or square wave
// (the DOB-DPF paper's 20 N disturbances, Figs. 6-7), or a staircase of equal steps (the
// 1-5 kg loads of its stiffness measurement, section 3.3), from a start time, for a
// duration or until replaced. At the flange, or at a point on a link.
#include <array>
#include <cmath>
#include <cstdint>

namespace hil::emu {

struct WrenchProfile {
  enum class Shape { kNone, kConstant, kSinusoid, kSquare, kSteps } shape = Shape::kNone;
  std::array<double, 3> force_n{};  // amplitude (kSteps: one step), robot base frame
  double frequency_hz = 0.0;
  int steps = 0;        // kSteps: force_n, 2 force_n, ... steps force_n, then held
  int64_t step_ns = 0;  // kSteps: how long each step lasts
  int link = -1;        // -1: the flange; else a link (0-based) at point_in_link
  std::array<double, 3> point_in_link{};  // m, that link's URDF frame
  int64_t start_ns = 0;
  int64_t duration_ns = 0;  // 0: until replaced

  std::array<double, 3> at(int64_t t_ns) const {
    if (shape == Shape::kNone || t_ns < start_ns) return {};
    if (duration_ns > 0 && t_ns >= start_ns + duration_ns) return {};
    double s = 1.0;
    const double phase = 2.0 * M_PI * frequency_hz * static_cast<double>(t_ns - start_ns) * 1e-9;
    if (shape == Shape::kSinusoid) s = std::sin(phase);
    if (shape == Shape::kSquare) s = std::sin(phase) >= 0.0 ? 1.0 : -1.0;
    if (shape == Shape::kSteps) {
      const int64_t k = step_ns > 0 ? (t_ns - start_ns) / step_ns + 1 : steps;
      s = static_cast<double>(k < steps ? k : steps);
    }
    return {s * force_n[0], s * force_n[1], s * force_n[2]};
  }
};

}  // namespace hil::emu
