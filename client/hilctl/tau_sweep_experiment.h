#pragma once
// `hilctl experiment tau-sweep`: the DOB-DPF paper's choice of the DPF time constant
// (section 4.1, Figs. 6-7). The arm holds its home pose under a 20 N sinusoidal, then
// square-wave force at the flange; for each tau, the peak flange displacement from the
// held position and the peak flange acceleration (ground truth), raw and band-limited.
#include <string>
#include <vector>

#include "hilctl/experiment_session.h"

namespace hil::client {

struct TauPoint {
  double tau_s = 0.0;  // 0: the reference controller (no DPF)
  double peak_error_mm = 0.0;
  double end_error_mm = 0.0;          // mean displacement over the last kEndWindowS of the run
  double peak_accel_m_s2 = 0.0;       // second differences of the 1 kHz ground truth
  double peak_accel_band_m_s2 = 0.0;  // the same below kAccelBandHz (the compensating motion)
};

// The paper's Figs. 6-7 come from a model without elastic link modes: its accelerations
// are those of the compensating motion. On the emulated arm a force step also rings the
// elastic joints (~35 m/s^2 at once, whatever the controller does); the band-limited
// figure (zero-phase, 2nd-order Butterworth) leaves that ringing out.
inline constexpr double kAccelBandHz = 20.0;
inline constexpr double kEndWindowS = 0.5;

struct TauSeries {
  std::string disturbance;
  std::vector<TauPoint> points;
  TauPoint reference;
};

struct TauSweepResult {
  std::vector<TauSeries> series;
  std::string out_dir;
};

TauSweepResult runTauSweep(const ExperimentOptions& options);
std::string formatTauSweepTable(const TauSweepResult& r);
std::string formatTauSweepJson(const TauSweepResult& r);

}  // namespace hil::client
