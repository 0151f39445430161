#pragma once
// `law: abdob` - the ABDOB paper's Cartesian PD with its acceleration-based disturbance
// observer (Fig. 2): tau_bar = J^T F - D_hat, F the PD of cartesian_pd.h, D_hat from an
// accelerometer on the arm (acceleration_observer.h). The controller knows how the
// sensor is mounted (the link the handshake names, its axes there from this config) and
// takes its specific force into the base frame with the encoder angles, adding gravity
// back on the axes it measures: X'' = R (f + R^T g) on those axes.
#include <array>
#include <string>
#include <vector>

#include "hil/ctl/control/acceleration_observer.h"
#include "hil/ctl/control/cartesian_pd.h"
#include "hil/ctl/control/control_law.h"

namespace hil::ctl {

struct AbdobConfig {
  CartesianPdConfig pd;
  std::string accelerometer;                                    // its name in the handshake
  Eigen::Matrix3d axes_in_mount = Eigen::Matrix3d::Identity();  // its axes on its link
  double nominal_mass_kg = 1.0;                                 // M* = m I (the paper's I)
  AccelerationObserver::Form form = AccelerationObserver::Form::kQ;
  double cutoff_hz = 2.0;             // eq. 16's Butterworth, at the control rate
  bool printed_coefficients = false;  // eq. 16 as printed (4 digits) instead of exact
  std::vector<std::string> links;     // the URDF's moving links, to find the sensor's
};

class AbdobLaw : public ControlLaw {
 public:
  // Throws std::runtime_error if the drive interface has no such accelerometer.
  AbdobLaw(const AbdobConfig& config, const LawSetup& setup);
  bool ready(const Measurement& m) override;  // its first valid sample
  void reset(const Measurement& m) override;
  const JointVector& update(const CycleInput& in) override;
  const LawSignals* signals() const override { return &signals_; }

 private:
  const Eigen::Vector3d& acceleration(const Measurement& m);
  void publish();

  AbdobConfig config_;
  const RigidBodyModel& model_;
  CartesianPd pd_;
  AccelerationObserver observer_;
  int sensor_ = -1, link_ = -1;  // link_ -1: on the flange
  std::array<int, 3> axis_of_channel_{};
  int channels_ = 0;
  Eigen::Vector3d acceleration_ = Eigen::Vector3d::Zero();  // base frame, gravity removed
  JointVector torque_;
  LawSignals signals_;  // x_fk, y_fk, z_fk, d_hat1..n, acc_x, acc_y, acc_z
};

LawBuilder readAbdobLaw(const YamlReader& root, const RobotDescription& robot);

}  // namespace hil::ctl
