#pragma once
// `hilctl experiment calibrate`, and the first step of every experiment that evaluates
// with the tracker: run the calibration program with a controller on the emulator, read
// the tracker samples back from the controller's log and fit the paper's HTMs.
#include <array>
#include <string>
#include <vector>

#include "hil/robot/tracker_calibration.h"
#include "hilctl/experiment_session.h"

namespace hil::client {

struct CalibrationSpec {
  std::string file;  // the calibration experiment YAML (it is also the program)
  std::string emulator_config;
  std::string controller;  // controller config that runs the moves
  Eigen::Vector3d t1_in_flange = Eigen::Vector3d::Zero();
  std::string flange_tracker = "t1";  // the tracker on the flange (T1 of Fig. 8)
  // The worktable's trackers: its origin, one on its x axis, one in its xy plane (T2-T4).
  std::array<std::string, 3> worktable_trackers{"t2", "t3", "t4"};
};

CalibrationSpec loadCalibrationSpec(const std::string& path);

struct CalibrationResult {
  TrackerCalibration calibration;
  std::string file;  // where it was written
  // Evaluation only: the calibrated tracker against ground truth where the arm rests.
  double rest_error_rms_mm = 0.0;
  // Ground truth against the commanded rest positions: the arm's own absolute error
  // there, which a calibration fitted to commanded positions (the paper's) inherits.
  double arm_error_rms_mm = 0.0;
  double axes_nonorthogonality_deg = 0.0;  // the largest |angle - 90 deg| between fitted axes
};

// Resets the arm (no payload), runs the program, writes `stem`.yaml.
CalibrationResult calibrateTracker(ExperimentSession& run, const CalibrationSpec& spec,
                                   const std::string& stem);

// Adds hil-controller's arguments that give a tracker-fed law the calibration `file` (in
// its config's tracker: block; a law without one ignores them, with a warning).
void addCalibrationArgs(std::vector<std::string>& args, const std::string& file);

CalibrationResult runCalibrateExperiment(const ExperimentOptions& options);
std::string formatCalibration(const CalibrationResult& r);
std::string formatCalibrationJson(const CalibrationResult& r);

}  // namespace hil::client
