#include "hil/ctl/sensing/tracker_joint_sensor.h"

namespace hil::ctl {

TrackerJointSensor::TrackerJointSensor(const TrackerCalibration& calibration,
                                       const Eigen::Vector3d& t1_in_flange,
                                       const InverseKinematics& ik, int joints)
    : station_to_robot_(calibration.robot_in_station.inverse()),
      t1_in_flange_(t1_in_flange),
      ik_(ik),
      gap_(JointVector::Zero(joints)),
      q_ext_(JointVector::Zero(joints)) {
  for (auto& m : motor_) m = JointVector::Zero(joints);
}

TrackerGapStatus TrackerJointSensor::update(int64_t now_ns, const TrackerFrame& t1,
                                            const JointVector& q_motor) {
  const int slot = (head_ + count_) % kHistory;
  times_[static_cast<size_t>(slot)] = now_ns;
  motor_[static_cast<size_t>(slot)] = q_motor;
  if (count_ < kHistory) {
    ++count_;
  } else {
    head_ = (head_ + 1) % kHistory;
  }
  if (!t1.valid) return TrackerGapStatus::kNoSample;
  if (t1.sample_time_ns == sample_time_ns_) return TrackerGapStatus::kHeld;

  // The encoder angles at the sample time: the newest entry not after it.
  const JointVector* at_sample = nullptr;
  for (int k = count_ - 1; k >= 0; --k) {
    const int i = (head_ + k) % kHistory;
    if (times_[static_cast<size_t>(i)] <= t1.sample_time_ns) {
      at_sample = &motor_[static_cast<size_t>(i)];
      break;
    }
  }
  if (at_sample == nullptr) return valid_ ? TrackerGapStatus::kHeld : TrackerGapStatus::kNoSample;

  const Eigen::Quaterniond q_station(t1.orientation_wxyz[0], t1.orientation_wxyz[1],
                                     t1.orientation_wxyz[2], t1.orientation_wxyz[3]);
  const Eigen::Matrix3d r = station_to_robot_.linear() * q_station.normalized().toRotationMatrix();
  const Eigen::Vector3d p_t1 =
      station_to_robot_ * Eigen::Vector3d(t1.position_m[0], t1.position_m[1], t1.position_m[2]);
  const Eigen::Vector3d flange = p_t1 - r * t1_in_flange_;
  JointVector q(at_sample->size());
  if (ik_.solve({flange, r.col(2)}, *at_sample, q) != IkStatus::kOk) {
    return TrackerGapStatus::kIkFailed;
  }
  q_ext_ = q;
  gap_ = *at_sample - q_ext_;
  sample_time_ns_ = t1.sample_time_ns;
  valid_ = true;
  return TrackerGapStatus::kNewSample;
}

}  // namespace hil::ctl
