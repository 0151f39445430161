#include "bench_support.h"

#include <time.h>

#include <fstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/run/control_cycle.h"
#include "hil/model/rigid_body_model.h"
#include "hil/session/session_client.h"
#include "hil/wire/drive_codec.h"
#include "hil_arm/robot.h"

namespace hil::bench {

Percentiles percentiles(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
  };
  return {at(0.5), at(0.9), at(0.99), v.back()};
}

int64_t monotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

Daemon startDaemon(const std::string& drive, const std::string& session, const std::string& timing,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> argv{executableDir() + "/hil-emulator",
                                "--drive",
                                drive,
                                "--session",
                                session,
                                "--timing",
                                timing};
  if (extra.empty()) argv.insert(argv.end(), {"--telemetry", session + "-telemetry"});
  argv.insert(argv.end(), extra.begin(), extra.end());
  Daemon d{ChildProcess::start(argv, "/tmp/hil-bench-emulator.log"), drive, session};
  zmq::context_t ctx(1);
  session::SessionClient probe(ctx, session, std::chrono::milliseconds(200));
  for (int i = 0; i < 50; ++i) {
    try {
      probe.status();
      return d;
    } catch (const session::SessionTimeout&) {
    }
  }
  throw std::runtime_error("hil-emulator did not start");
}

namespace {
long statusKb(int pid, const char* key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}
}  // namespace

long peakRssKb(int pid) {
  return statusKb(pid, "VmHWM:");
}

long residentKb(int pid) {
  return statusKb(pid, "VmRSS:");
}

ClosedLoop closedLoop(const std::string& drive_endpoint, int n, bool realtime) {
  const ctl::ControllerConfig cfg =
      ctl::loadControllerConfig(kSrc + "/configs/controller/dobdpf_conventional.yaml");
  const RigidBodyModel model(cfg.robot, cfg.gravity);
  const auto kinematics = cfg.kinematics(model);
  hil_arm::ConnectOptions options;
  options.name = "hil-bench";
  options.timeout = std::chrono::milliseconds(2000);
  hil_arm::Robot robot(drive_endpoint, options);  // the SDK, as hil-controller drives
  const HandshakeInfo& hs = robot.info();
  const auto law = cfg.law({hs, model, *kinematics, hs.controlPeriodS()});
  ctl::ReferenceSample ref;  // hold the pose it finds
  ref.q = robot.read().q;
  ref.qd = ref.qdd = JointVector::Zero(hs.dof());
  law->reset(ctl::measurementOf(robot.read()));
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  const auto t0 = Clock::now();
  for (int k = 1; k <= n; ++k) {
    const hil_arm::RobotState& s = robot.read();
    robot.send(hil_arm::Torques(law->update({ctl::measurementOf(s), ref, s.tau_applied, 0})));
    const auto a = Clock::now();
    // In realtime the feedback of a period comes whether or not we sent: wait for the one
    // that follows our command.
    while (robot.receive().sequence < robot.lastCommand().sequence && realtime) {
    }
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  ClosedLoop out;
  DriveCodec codec;
  const hil_arm::RobotState& last = robot.read();
  DriveCommandFrame cmd;  // the sizes of the last exchange, for the ping-pong's frames
  cmd.joint_count = hs.dof();
  cmd.sequence = robot.lastCommand().sequence;
  cmd.enable = true;
  for (int i = 0; i < hs.dof(); ++i) {
    cmd.voltage[static_cast<size_t>(i)] = robot.lastCommand().setpoint[static_cast<size_t>(i)];
  }
  out.request_bytes = codec.encodeCommand(cmd).size();
  DriveFeedbackFrame fb;
  fb.joint_count = hs.dof();
  fb.sequence = last.sequence;
  fb.drive_time_ns = last.time_ns;
  fb.encoder_counts = last.encoder_counts;
  fb.status = last.status;
  fb.sensor_count = last.sensor_count;
  fb.sensors = last.sensors;
  out.reply_bytes = codec.encodeFeedback(fb).size();
  out.figures = {n / total, percentiles(rtt)};
  robot.stop();
  return out;
}

}  // namespace hil::bench
