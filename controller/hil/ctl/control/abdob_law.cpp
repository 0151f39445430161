#include "hil/ctl/control/abdob_law.h"

#include <stdexcept>

#include "hil/util/yaml_shapes.h"
#include "hil/wire/sensor_views.h"

namespace hil::ctl {
namespace {

BiquadCoefficients filterOf(const AbdobConfig& c, double period_s) {
  if (!c.printed_coefficients) return butterworthLowPass(c.cutoff_hz, period_s);
  // Eq. 16 and its difference equation as printed: b 0.0036, 0.0072, 0.0036; a1 = 1.8227,
  // a2 = -0.837 in y = a1 y1 + a2 y2 + ... (DC gain 1.0070).
  return {0.0036, 0.0072, 0.0036, -1.8227, 0.837};
}

}  // namespace

AbdobLaw::AbdobLaw(const AbdobConfig& c, const LawSetup& s)
    : config_(c),
      model_(s.model),
      pd_(c.pd, s.model, s.period_s),
      observer_(c.form, filterOf(c, s.period_s), c.nominal_mass_kg, s.model.dof()),
      torque_(JointVector::Zero(s.model.dof())) {
  sensor_ = findSensor(s.drive, c.accelerometer);
  if (sensor_ < 0 || s.drive.sensors[static_cast<size_t>(sensor_)].kind != "accelerometer") {
    throw std::runtime_error("the drive interface has no accelerometer '" + c.accelerometer + "'");
  }
  const SensorInfo& info = s.drive.sensors[static_cast<size_t>(sensor_)];
  for (const std::string& ch : info.channels) {
    if (channels_ == 3 || (ch != "x" && ch != "y" && ch != "z")) {
      throw std::runtime_error("accelerometer '" + c.accelerometer + "' has channel '" + ch +
                               "' (expected up to three of x, y, z)");
    }
    axis_of_channel_[static_cast<size_t>(channels_++)] = ch == "x" ? 0 : ch == "y" ? 1 : 2;
  }
  if (info.mounted_on != "flange") {
    for (size_t i = 0; i < c.links.size(); ++i)
      link_ = c.links[i] == info.mounted_on ? static_cast<int>(i) : link_;
    if (link_ < 0) {
      throw std::runtime_error("accelerometer '" + c.accelerometer + "' is on '" + info.mounted_on +
                               "', not a link of the controller's robot");
    }
  }
  signals_.names = {"x_fk", "y_fk", "z_fk"};
  signals_.units = {"m", "m", "m"};
  for (int i = 0; i < s.model.dof(); ++i) {
    signals_.names.push_back("d_hat" + std::to_string(i + 1));  // a joint torque
    signals_.units.push_back("N m");
  }
  for (const char* n : {"acc_x", "acc_y", "acc_z"}) {
    signals_.names.push_back(n);
    signals_.units.push_back("m/s^2");
  }
}

bool AbdobLaw::ready(const Measurement& m) {
  return m.state.sensors[static_cast<size_t>(sensor_)].valid;
}

// The specific force f in the sensor's axes (zero on axes it lacks) to the acceleration
// in the base frame: R^T a = f + R^T g on the measured axes. An invalid sample (beyond
// the range, say) leaves the last one.
const Eigen::Vector3d& AbdobLaw::acceleration(const Measurement& m) {
  const SensorSample& s = m.state.sensors[static_cast<size_t>(sensor_)];
  if (!s.valid) return acceleration_;
  const Eigen::Matrix3d mount = link_ < 0 ? model_.flangePose(m.q_motor).linear()
                                          : model_.linkPose(m.q_motor, link_).linear();
  const Eigen::Matrix3d r = mount * config_.axes_in_mount;
  const Eigen::Vector3d g_sensor = r.transpose() * model_.gravity();
  Eigen::Vector3d a_sensor = Eigen::Vector3d::Zero();
  for (int k = 0; k < channels_; ++k) {
    const int axis = axis_of_channel_[static_cast<size_t>(k)];
    a_sensor(axis) = s.values[static_cast<size_t>(k)] + g_sensor(axis);
  }
  acceleration_ = r * a_sensor;
  return acceleration_;
}

void AbdobLaw::reset(const Measurement& m) {
  pd_.reset(m.q_motor);
  observer_.reset(acceleration(m), pd_.jacobian());
  torque_.setZero(m.q_motor.size());
}

const JointVector& AbdobLaw::update(const CycleInput& in) {
  const Eigen::Vector3d& f = pd_.force(in.measured.q_motor, in.ref);
  const JointVector& d_hat =
      observer_.update(acceleration(in.measured), pd_.jacobian(), in.torque_applied);
  torque_ = pd_.jacobian().transpose() * f - d_hat;
  publish();
  return torque_;
}

void AbdobLaw::publish() {
  size_t k = 0;
  for (int i = 0; i < 3; ++i) signals_.values[k++] = pd_.position()(i);
  for (int i = 0; i < observer_.estimate().size(); ++i)
    signals_.values[k++] = observer_.estimate()(i);
  for (int i = 0; i < 3; ++i) signals_.values[k++] = acceleration_(i);
}

LawBuilder readAbdobLaw(const YamlReader& root, const RobotDescription& robot) {
  AbdobConfig c;
  c.pd = readCartesianPd(root.child("cartesian_pd"));
  const YamlReader a = root.child("abdob");
  a.onlyKeys({"accelerometer", "axes_rpy_deg", "nominal_mass_kg", "form", "filter"});
  c.accelerometer = a.text("accelerometer");
  if (a.has("axes_rpy_deg")) c.axes_in_mount = readRpy(a, "axes_rpy_deg");
  c.nominal_mass_kg = a.number("nominal_mass_kg", 1e-3, 1e3, 1.0);
  const std::string form = a.text("form", "q");
  if (form != "q" && form != "literal") a.fail("form", "must be q or literal, not '" + form + "'");
  c.form = form == "q" ? AccelerationObserver::Form::kQ : AccelerationObserver::Form::kLiteral;
  if (a.has("filter")) {
    const YamlReader f = a.child("filter");
    f.onlyKeys({"cutoff_hz", "coefficients"});
    c.cutoff_hz = f.number("cutoff_hz", 0.01, 1e4, c.cutoff_hz);
    const std::string k = f.text("coefficients", "exact");
    if (k != "exact" && k != "printed") f.fail("coefficients", "must be exact or printed");
    c.printed_coefficients = k == "printed";
  }
  for (const JointDescription& j : robot.joints) c.links.push_back(j.child_link);
  return [c](const LawSetup& s) { return std::make_unique<AbdobLaw>(c, s); };
}

}  // namespace hil::ctl
