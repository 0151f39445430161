#pragma once
// An external force as a function of emulator time: constant, sinusoid or square wave
// (the DOB-DPF paper's 20 N disturbances, Figs. 6-7), or a staircase of equal steps (the
// 1-5 kg loads of its stiffness measurement, section 3.3), from a start time, for a
// duration or until replaced. At the flange, or at a point on a link.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace hil::emu {

struct WrenchProfile {
  enum class Shape { kNone, kConstant, kSinusoid, kSquare, kSteps, kTable } shape = Shape::kNone;
  std::array<double, 3> force_n{};  // amplitude (kSteps: one step), robot base frame
  double frequency_hz = 0.0;
  int steps = 0;        // kSteps: force_n, 2 force_n, ... steps force_n, then held
  int64_t step_ns = 0;  // kSteps: how long each step lasts
  int link = -1;        // -1: the flange; else a link (0-based) at point_in_link
  std::array<double, 3> point_in_link{};  // m, that link's URDF frame
  // kTable: (time from the start, force) samples, times increasing (a CSV of a measured
  // cutting force, say). Filled when the profile is set, only read in the cycle.
  struct Sample {
    int64_t t_ns;
    std::array<double, 3> force_n;
  };
  std::vector<Sample> table;
  int64_t start_ns = 0;
  int64_t duration_ns = 0;  // 0: until replaced

  std::array<double, 3> at(int64_t t_ns) const {
    if (shape == Shape::kNone || t_ns < start_ns) return {};
    if (duration_ns > 0 && t_ns >= start_ns + duration_ns) return {};
    if (shape == Shape::kTable) return fromTable(t_ns - start_ns);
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

 private:
  std::array<double, 3> fromTable(int64_t t) const {
    if (table.empty() || t < table.front().t_ns) return {};
    if (t >= table.back().t_ns) return table.back().force_n;
    const auto hi = std::upper_bound(table.begin(), table.end(), t,
                                     [](int64_t v, const Sample& s) { return v < s.t_ns; });
    const auto lo = hi - 1;
    const double u = static_cast<double>(t - lo->t_ns) / static_cast<double>(hi->t_ns - lo->t_ns);
    std::array<double, 3> f{};
    for (size_t i = 0; i < 3; ++i) f[i] = lo->force_n[i] + u * (hi->force_n[i] - lo->force_n[i]);
    return f;
  }
};

}  // namespace hil::emu
