#pragma once
// The external sensor of the DPF and fully closed laws: tracker T1's pose, taken into
// the robot frame with the calibrated HTM, gives the flange pose and, through the paper's
// IK, the joint angles the links really have. Their gap to the motor encoders
// (x_int - x_ext of eq. 2) is formed against the encoder angles *at the tracker's sample
// time*, so that neither the tracker's latency nor its slower rate reads as deflection
// (the time skew the paper warns of). Between samples the last gap is held.
#include <array>
#include <cstdint>

#include "hil/ctl/kinematics/inverse_kinematics.h"
#include "hil/model/joint_vector.h"
#include "hil/robot/tracker_calibration.h"
#include "hil/wire/sensor_views.h"

namespace hil::ctl {

enum class TrackerGapStatus { kHeld, kNewSample, kNoSample, kIkFailed };

class TrackerJointSensor {
 public:
  TrackerJointSensor(const TrackerCalibration& calibration, const Eigen::Vector3d& t1_in_flange,
                     const InverseKinematics& ik, int joints);
  // Once per period with the feedback's time, T1's latest sample and the encoder angles.
  TrackerGapStatus update(int64_t now_ns, const TrackerFrame& t1, const JointVector& q_motor);
  bool valid() const { return valid_; }
  // No usable sample, or the last one older than `limit_ns` at `now_ns` (occluded or
  // lost tracker): the laws then fall back to the semi-closed loop.
  bool stale(int64_t now_ns, int64_t limit_ns) const {
    return !valid_ || now_ns - sample_time_ns_ > limit_ns;
  }
  const JointVector& gap() const { return gap_; }            // x_int - x_ext, held
  const JointVector& jointAngles() const { return q_ext_; }  // at the last sample
  int64_t sampleTimeNs() const { return sample_time_ns_; }

 private:
  static constexpr int kHistory = 128;  // periods of encoder angles kept for alignment
  Eigen::Isometry3d station_to_robot_;
  Eigen::Vector3d t1_in_flange_;
  const InverseKinematics& ik_;
  std::array<int64_t, kHistory> times_{};
  std::array<JointVector, kHistory> motor_{};
  int head_ = 0, count_ = 0;
  bool valid_ = false;
  int64_t sample_time_ns_ = -1;
  JointVector gap_, q_ext_;
};

}  // namespace hil::ctl
