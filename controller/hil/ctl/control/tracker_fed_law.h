#pragma once
// What the laws on tracker T1 share (tracker-dpf, fully-closed): the gap between the
// encoder angles and the joint angles the tracker measures (x_int - x_ext of eq. 2, at
// the tracker's sample time), a first sample before anything moves, and the fall-back
// to the semi-closed loop when the tracker goes stale (the last correction held).
#include <string>

#include "hil/ctl/control/control_law.h"
#include "hil/ctl/control/semi_closed_loop_config.h"
#include "hil/ctl/sensing/tracker_joint_sensor.h"
#include "hil/robot/tracker_calibration.h"

namespace hil::ctl {

struct TrackerFedConfig {
  SemiClosedLoopConfig loop;
  std::string sensor;  // the tracker on the flange (empty: the first one the drive lists there)
  TrackerCalibration calibration;
  Eigen::Vector3d t1_in_flange = Eigen::Vector3d::Zero();
  double stale_after_s = 0.05;  // 12 samples at 250 Hz
};

class TrackerFedLaw : public ControlLaw {
 public:
  bool ready(const Measurement& m) override;
  JointVector linkAngles(const Measurement&) const override { return tracker_.jointAngles(); }
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;
  LawReport report() const override {
    return {{"tracker_stale_cycles", static_cast<double>(stale_cycles_)}};
  }

 protected:
  TrackerFedLaw(const TrackerFedConfig& config, const LawSetup& setup, const char* what);
  // The position correction from this period's gap (fully closed: the gap itself).
  virtual const JointVector& correction(const JointVector& gap) = 0;
  // Where the correction starts from when the run starts.
  virtual void resetCorrection(const JointVector& gap) = 0;

 private:
  const TrackerFrame t1(const hil_arm::RobotState& f) const;
  TrackerFedConfig config_;
  const char* what_;
  int sensor_index_;
  TrackerJointSensor tracker_;
  SemiClosedLoop loop_;
  JointVector held_;
  int64_t stale_ns_;
  bool stale_ = false;
  uint64_t stale_cycles_ = 0;
};

// The `tracker:` section and the loops (an experiment sets its fresh calibration:
// --set tracker.calibration=FILE).
TrackerFedConfig readTrackerFed(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
