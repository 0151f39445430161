#pragma once
// `hilctl experiment tau-sweep`: the DOB-DPF paper's choice of the DPF time constant
// (section 4.1, Figs. 6-7). The arm holds its home pose under a 20 N sinusoidal, then
// square-wave force at the flange; for each tau, the peak flange displacement from the
// held position and the peak flange acceleration (ground truth).
#include <string>
#include <vector>

#include "hilctl/experiment_session.h"

namespace hil::client {

struct TauPoint {
  double tau_s = 0.0;  // 0: the reference controller (no DPF)
  double peak_error_mm = 0.0;
  double peak_accel_m_s2 = 0.0;
};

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
