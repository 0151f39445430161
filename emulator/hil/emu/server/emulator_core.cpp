#include "hil/emu/server/emulator_core.h"

#include <cmath>
#include <filesystem>
#include <string>

#include "hil/emu/plant/plant_model_error.h"
#include "hil/util/config_error.h"

namespace hil::emu {
namespace {

// The drives as built, the quick stop's rotors, the configured brakes and watchdog.
DrivePathSetting drivePathSetting(const EmulatorConfig& c, const AsBuilt& as_built) {
  DrivePathSetting s{c.command_interface,
                     c.command_range_v,
                     c.timing_mode,
                     c.watchdog_periods,
                     c.watchdog_reaction,
                     c.quick_stop_s,
                     {}};
  for (size_t k = 0; k < as_built.drives.size(); ++k) {
    const JointDriveTrain& j = as_built.plant.joints[k];
    s.joints.push_back(
        {as_built.drives[k], j.reflectedInertia(), j.gear_ratio, c.plant.joints[k].brake});
  }
  return s;
}

}  // namespace

// The plant refuses a model it cannot integrate (PlantModelError, naming its key): that
// is the config's error.
EmulatorCore::EmulatorCore(const EmulatorConfig& config) try
    : EmulatorCore(config, applyAsBuilt(config)) {
} catch (const PlantModelError& e) {
  throw ConfigError(config.file, e.configKey(), e.what());
}

EmulatorCore::EmulatorCore(const EmulatorConfig& config, const AsBuilt& as_built)
    : config_(config),
      plant_(as_built.plant),
      drives_(drivePathSetting(config, as_built)),
      instruments_(as_built.encoders, config.sensors, config.file),
      scenario_(plant_.dof()),
      history_(config.history_samples) {
  faults_.setLatency(config.latency);
  WireError e;
  if (!setFaultSchedule(config.faults, e)) throw ConfigError(config.file, "faults", e.message);
  reset({});
}

bool EmulatorCore::setFaultSchedule(const FaultScheduleText& text, WireError& error) {
  FaultSchedule schedule;
  const FaultInjector::Targets targets{dof(), instruments_.trackers(),
                                       instruments_.accelerometers()};
  if (!makeFaultSchedule(text, schedule, error) || !faults_.setSchedule(schedule, targets, error)) {
    return false;
  }
  schedule_text_ = text;
  return true;
}

bool EmulatorCore::validateJointPositions(const std::vector<double>& q, WireError& error) const {
  if (q.empty()) return true;
  if (q.size() != static_cast<size_t>(dof())) {
    error = {ErrorCode::kWrongJointCount, "reset gives " + std::to_string(q.size()) +
                                              " joint positions, the robot has " +
                                              std::to_string(dof()) + " joints"};
    return false;
  }
  for (size_t i = 0; i < q.size(); ++i) {
    const auto& j = config_.plant.robot.joints[i];
    if (!std::isfinite(q[i]) || q[i] < j.lower || q[i] > j.upper) {
      error = {ErrorCode::kOutOfRange, "reset asks joint " + std::to_string(i + 1) + " (" + j.name +
                                           ") for " + std::to_string(q[i]) +
                                           " rad, outside its limits [" + std::to_string(j.lower) +
                                           ", " + std::to_string(j.upper) + "] rad"};
      return false;
    }
  }
  return true;
}

HandshakeInfo EmulatorCore::handshake() const {
  HandshakeInfo h;
  h.robot_name = config_.plant.robot.name;
  // The drive interface reports nominal (data-sheet) figures, not the as-built ones.
  for (int i = 0; i < dof(); ++i) {
    const auto k = static_cast<size_t>(i);
    const DriveParams& d = config_.drives[k];
    h.joints.push_back({config_.plant.robot.joints[k].name, config_.encoders[k].counts_per_rev,
                        config_.plant.joints[k].gear_ratio, d.rated_torque, d.voltage_limit,
                        static_cast<uint32_t>(d.max_torque_permille)});
  }
  h.command_interface = commandInterface();
  h.control_period_ns = config_.plant.period_ns;
  h.timing_mode = config_.timing_mode;
  h.watchdog_periods = config_.watchdog_periods;
  h.fault_word = drives_.faultWord();  // a new controller must see what it has to reset
  h.sensors = instruments_.sensorInfos();
  h.server_kind = ServerKind::kEmulator;
  h.drive_interface =
      "emulated plant (" + std::filesystem::path(config_.file).filename().string() + ")";
  return h;
}

void EmulatorCore::accept(const DriveCommandFrame& c) {
  drives_.accept(c, state_.step, faults_.onCommand(c.sequence, state_.time_ns));
}

void EmulatorCore::beginSession() {
  drives_.beginSession();
  instruments_.beginSession();
}

const DriveFeedbackFrame& EmulatorCore::advance() {
  const FaultEffects& fx = faults_.beginPeriod(state_.time_ns, config_.plant.period_ns);
  if (fx.restart) {
    // The drive interface comes back up; the server ends the lease (takeRestart).
    drives_.restart();
    instruments_.beginSession();
    restart_pending_ = true;
  }
  if (fx.payload_drop) state_.payload_kg = 0.0;
  PlantInput in = drives_.period(fx, state_);
  scenario_.applyForce(state_.time_ns, in);
  return measure(plant_.step(in, state_));
}

// Ground truth of the period, then the feedback frame.
const DriveFeedbackFrame& EmulatorCore::measure(const FlangeTruth& f) {
  TruthSample t;
  t.step = state_.step;
  t.time_ns = state_.time_ns;
  t.q = state_.q;
  t.phi = state_.phi;
  t.flange = {f.position.x(), f.position.y(), f.position.z()};
  history_.push(t);
  const SensorContext context{state_.time_ns, state_, plant_, f};
  const DriveReport report{drives_.following().sequence, drives_.status(), drives_.faultWord()};
  return instruments_.measure(context, report, faults_);
}

std::vector<double> EmulatorCore::reset(const std::vector<double>& q) {
  JointArray target = config_.plant.home;
  if (!q.empty()) {
    for (size_t i = 0; i < q.size() && i < static_cast<size_t>(kMaxJoints); ++i) target[i] = q[i];
  }
  state_ = plant_.equilibrium(target, state_.payload_kg);
  scenario_.clearWrench();  // a reset starts undisturbed; the payload stays attached
  history_.clear();
  instruments_.beginSession();
  instruments_.reset();
  drives_.reset();  // the testbed starts again: no latched fault
  faults_.arm();
  restart_pending_ = false;
  measure(plant_.flange(state_));
  return {target.begin(), target.begin() + dof()};
}

}  // namespace hil::emu
