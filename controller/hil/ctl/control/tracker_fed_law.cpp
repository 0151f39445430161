#include "hil/ctl/control/tracker_fed_law.h"

#include <cstdio>
#include <stdexcept>

namespace hil::ctl {
namespace {

int flangeTracker(const HandshakeInfo& d, const std::string& name) {
  for (size_t i = 0; i < d.sensors.size(); ++i) {
    const SensorInfo& s = d.sensors[i];
    if (s.kind != "tracker") continue;
    if (name.empty() ? s.mounted_on == "flange" : s.name == name) return static_cast<int>(i);
  }
  throw std::runtime_error(name.empty() ? "the drive interface lists no tracker on the flange"
                                        : "the drive interface lists no tracker '" + name + "'");
}

}  // namespace

TrackerFedLaw::TrackerFedLaw(const TrackerFedConfig& c, const LawSetup& s, const char* what)
    : config_(c),
      what_(what),
      sensor_index_(flangeTracker(s.drive, c.sensor)),
      tracker_(c.calibration, c.t1_in_flange, s.kinematics, s.model.dof()),
      loop_(s.model, c.loop.gains, gearRatios(s.drive), c.loop.options, s.period_s),
      held_(JointVector::Zero(s.model.dof())),
      stale_ns_(static_cast<int64_t>(c.stale_after_s * 1e9)) {}

const TrackerFrame TrackerFedLaw::t1(const hil_arm::RobotState& f) const {
  return sensor_index_ < f.sensor_count ? trackerPose(f.sensors[static_cast<size_t>(sensor_index_)])
                                        : TrackerFrame{};
}

bool TrackerFedLaw::ready(const Measurement& m) {
  return tracker_.update(m.time_ns, t1(m.state), m.q_motor) == TrackerGapStatus::kNewSample;
}

void TrackerFedLaw::reset(const Measurement& m) {
  loop_.reset(m.q_motor);
  resetCorrection(tracker_.gap());
  held_ = tracker_.gap();
}

const JointVector& TrackerFedLaw::update(const CycleInput& in) {
  const Measurement& m = in.measured;
  (void)tracker_.update(m.time_ns, t1(m.state), m.q_motor);
  const bool stale = tracker_.stale(m.time_ns, stale_ns_);
  if (stale != stale_) {
    // Said once per episode: the cycle does not print otherwise.
    std::fprintf(stderr,
                 stale ? "hil-controller: tracker stale at %.3f s: semi-closed loop, holding the "
                         "last correction\n"
                       : "hil-controller: tracker back at %.3f s: %s again\n",
                 static_cast<double>(m.time_ns) * 1e-9, what_);
    stale_ = stale;
  }
  if (stale) {
    ++stale_cycles_;  // the semi-closed loop, with the correction it last had
  } else {
    held_ = correction(tracker_.gap());
  }
  return loop_.update({&in.ref.q, &in.ref.qd, &in.ref.qdd}, m.q_motor, &held_);
}

TrackerFedConfig readTrackerFed(const YamlReader& root, const RobotDescription& robot) {
  TrackerFedConfig c;
  c.loop = readSemiClosedLoop(root, robot.dof());
  if (c.loop.options.deflection_compensation) {
    root.fail("feedforward",
              "deflection_compensation must be false with a tracker-fed law: the tracker sees "
              "the self-weight deflection, adding G/k would count it twice");
  }
  const YamlReader t = root.child("tracker");
  t.onlyKeys({"sensor", "calibration", "t1_in_flange_m", "stale_after_s"});
  c.sensor = t.text("sensor", "");
  c.stale_after_s = t.number("stale_after_s", 0.001, 10.0, c.stale_after_s);
  const auto at = t.numbers("t1_in_flange_m", 3, -1.0, 1.0);
  c.t1_in_flange = Eigen::Vector3d(at[0], at[1], at[2]);
  c.calibration = loadTrackerCalibration(t.path("calibration"));
  return c;
}

}  // namespace hil::ctl
