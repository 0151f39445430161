#include "hil_arm/robot.h"

#include <unistd.h>

#include <cmath>
#include <cstring>

#include "hil/net/curve_keys.h"
#include "hil/sdk/drive_link_factory.h"
#include "hil/sdk/fault_text.h"
#include "hil/sdk/handshake_reply.h"
#include "hil/sdk/joint_angles.h"
#include "hil/sdk/robot_impl.h"
#include "hil_arm/stop_signals.h"

namespace hil_arm {

void Robot::Impl::connect(std::unique_ptr<hil::sdk::DriveLink> drive, const std::string& name,
                          std::chrono::milliseconds wait) {
  link = std::move(drive);
  timeout = wait;
  info = link->connect(name, timeout);
  state.info = &info;
  state.tau_applied = JointVector::Zero(info.dof());
  command.joint_count = info.dof();
  command.interface = info.command_interface;
  try {
    (void)awaitState();  // the first frame follows the handshake
  } catch (...) {
    link->goodbye();
    throw;
  }
}

void Robot::Impl::fill() {
  state.cycle = states++;
  state.time_ns = frame.drive_time_ns;
  state.sequence = frame.sequence;
  state.q = hil::sdk::jointAngles(frame, info);
  state.encoder_counts = frame.encoder_counts;
  state.status = frame.status;
  state.fault_word = frame.fault_word;
  state.sensors = frame.sensors;
  state.sensor_count = frame.sensor_count;
}

// A latched fault or a drive that reports one: the loop cannot go on.
void Robot::Impl::checkFaults() const {
  if (state.fault_word != 0) {
    throw DriveFault("the drive interface reports " + hil::sdk::faultWordText(state.fault_word) +
                         ", latched: " + hil::sdk::howToClear(state.fault_word, info.server_kind),
                     state.fault_word);
  }
  for (int i = 0; i < state.dof(); ++i) {
    const uint32_t status = state.status[static_cast<size_t>(i)];
    if (status & (status_bit::kWatchdog | status_bit::kFault | status_bit::kEstop)) {
      throw DriveFault("drive " + std::to_string(i + 1) + " reports a fault (status " +
                           std::to_string(status) + ")",
                       state.fault_word);
    }
  }
}

void Robot::Impl::fail(const hil::WireError& e) {
  const std::string text = std::string("drive error (") + hil::toString(e.code) +
                           ") after command " + std::to_string(sequence) + ": " + e.message;
  if (e.code == hil::ErrorCode::kNotConnected) throw ConnectionClosed(text);
  throw CommandRefused(text, static_cast<int>(e.code), hil::toString(e.code));
}

const RobotState& Robot::Impl::awaitState() {
  if (const int sig = StopSignals::received(); sig != 0) {
    throw Interrupted("stopped by signal " + std::to_string(sig), sig);
  }
  hil::sdk::ReceiveStatus status = hil::sdk::ReceiveStatus::kError;
  try {
    status = link->receive(frame, error, timeout);
  } catch (const zmq::error_t& e) {  // EINTR: a signal ended the wait
    if (const int sig = StopSignals::received(); sig != 0) {
      throw Interrupted("stopped by signal " + std::to_string(sig), sig);
    }
    throw NetworkException(std::string("drive receive failed: ") + e.what());
  }
  switch (status) {
    case hil::sdk::ReceiveStatus::kFeedback:
      fill();
      return state;
    case hil::sdk::ReceiveStatus::kTimeout:
      if (const int sig = StopSignals::received(); sig != 0) {
        throw Interrupted("stopped by signal " + std::to_string(sig), sig);
      }
      throw FeedbackLost("feedback lost: nothing for " + std::to_string(timeout.count()) +
                         " ms after command " + std::to_string(sequence) +
                         " (the drive interface's feedback was late, not this side's command: " +
                         (info.server_kind == ServerKind::kBridge ? "hil-bridge" : "the emulator") +
                         " stalled or is gone)");
    case hil::sdk::ReceiveStatus::kError:
      break;
  }
  fail(error);
}

void Robot::Impl::sendFrame() {
  command.sequence = ++sequence;
  // The time of the state it answers, on the controller's count of periods.
  command.controller_time_ns = static_cast<int64_t>(state.cycle) * info.control_period_ns;
  if (!link->send(command)) {
    throw NetworkException("the drive endpoint does not accept commands");
  }
  last.sequence = command.sequence;
  last.enable = command.enable;
  last.interface = command.interface;
  last.joint_count = command.joint_count;
  for (size_t i = 0; i < static_cast<size_t>(command.joint_count); ++i) {
    last.setpoint[i] = command.setpoint(i);
  }
}

const RobotState& Robot::Impl::stepDisabled(bool fault_reset) {
  command.enable = false;
  command.fault_reset = fault_reset;
  command.voltage.fill(0.0);
  command.torque_permille.fill(0);
  state.tau_applied.setZero();
  sendFrame();
  command.fault_reset = false;
  return awaitState();
}

Robot::Robot(const std::string& endpoint, const ConnectOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const hil::net::Security security =
      hil::net::curveClient(options.curve_key_file, options.server_key_file);
  impl_->connect(hil::sdk::makeDriveLink(impl_->ctx, endpoint, security),
                 options.name.empty() ? hil::sdk::defaultClientName("hil-arm") : options.name,
                 options.timeout);
}

Robot::Robot(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Robot::~Robot() {
  stop();
}
Robot::Robot(Robot&&) noexcept = default;
Robot& Robot::operator=(Robot&& other) noexcept {
  if (this != &other) {
    stop();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

const RobotInfo& Robot::info() const {
  return impl_->info;
}
const RobotState& Robot::read() const {
  return impl_->state;
}
const Command& Robot::lastCommand() const {
  return impl_->last;
}

void Robot::send(const Torques& torques) {
  Impl& r = *impl_;
  if (r.stopped) throw Exception("the robot has stopped: its lease is released");
  if (torques.tau_nm.size() != r.info.dof()) {
    stop();
    throw Exception("torques for " + std::to_string(torques.tau_nm.size()) +
                    " joints; the arm has " + std::to_string(r.info.dof()));
  }
  for (int i = 0; i < torques.tau_nm.size(); ++i) {
    if (!std::isfinite(torques.tau_nm(i))) {
      stop();
      throw Exception("joint " + std::to_string(i + 1) + "'s torque is not finite");
    }
  }
  r.command.enable = true;
  r.state.saturated = r.scaling.toCommand(torques.tau_nm, r.command, r.state.tau_applied);
  try {
    r.sendFrame();
  } catch (...) {
    stop();
    throw;
  }
}

const RobotState& Robot::receive() {
  Impl& r = *impl_;
  if (r.stopped) throw Exception("the robot has stopped: its lease is released");
  try {
    r.awaitState();
    r.checkFaults();
    return r.state;
  } catch (...) {
    stop();  // drives off and the lease released before the caller hears of it
    throw;
  }
}

const RobotState& Robot::step(const Torques& torques) {
  send(torques);
  return receive();
}

const RobotState& Robot::stepDisabled() {
  Impl& r = *impl_;
  if (r.stopped) throw Exception("the robot has stopped: its lease is released");
  try {
    return r.stepDisabled(false);
  } catch (...) {
    stop();
    throw;
  }
}

void Robot::resetFaults() {
  Impl& r = *impl_;
  if (r.state.fault_word == 0) return;
  try {
    for (int k = 0; k < 100 && r.state.fault_word != 0; ++k) (void)r.stepDisabled(true);
  } catch (...) {
    stop();
    throw;
  }
  if (r.state.fault_word != 0) {
    throw DriveFault("fault reset refused: " + hil::sdk::faultWordText(r.state.fault_word) +
                         " is still latched (" +
                         hil::sdk::whyStillLatched(r.state.fault_word, r.info.server_kind) + ")",
                     r.state.fault_word);
  }
}

uint64_t Robot::control(const Callback& callback) {
  StopSignals signals;
  Impl& r = *impl_;
  const double period_s = r.info.controlPeriodS();
  uint64_t cycles = 0;
  try {
    r.checkFaults();
    for (const RobotState* s = &r.state;; s = &receive()) {
      const Torques t = callback(*s, period_s);
      send(t);
      ++cycles;
      if (t.finished) break;
    }
    (void)receive();       // the last command's period
    (void)stepDisabled();  // and the drives off
  } catch (...) {
    stop();
    throw;
  }
  return cycles;
}

void Robot::stop() noexcept {
  if (!impl_ || impl_->stopped) return;
  impl_->stopped = true;
  try {
    impl_->command.enable = false;
    impl_->command.voltage.fill(0.0);
    impl_->command.torque_permille.fill(0);
    impl_->sendFrame();
    impl_->link->goodbye();
  } catch (...) {  // the drive interface's watchdog is the last line
  }
}

}  // namespace hil_arm

namespace hil::sdk {

hil_arm::Robot connectRobot(std::unique_ptr<DriveLink> link, const std::string& name,
                            std::chrono::milliseconds timeout) {
  auto impl = std::make_unique<hil_arm::Robot::Impl>();
  impl->connect(std::move(link), name, timeout);
  return hil_arm::Robot(std::move(impl));
}

std::string defaultClientName(const std::string& program) {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "unknown-host");
  return program + "@" + std::string(host) + ":" + std::to_string(getpid());
}

}  // namespace hil::sdk
