#include "bench_support.h"

#include <time.h>

#include <fstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/drive/drive_link_factory.h"
#include "hil/ctl/drive/joint_angles.h"
#include "hil/ctl/model/rigid_body_model.h"
#include "hil/ctl/run/drive_scaling.h"
#include "hil/net/session_client.h"
#include "hil/wire/drive_codec.h"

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
  net::SessionClient probe(ctx, session, std::chrono::milliseconds(200));
  for (int i = 0; i < 50; ++i) {
    try {
      probe.status();
      return d;
    } catch (const net::SessionTimeout&) {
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
  const ctl::RigidBodyModel model(cfg.robot, cfg.gravity);
  const auto kinematics = cfg.kinematics(model);
  zmq::context_t ctx(1);
  const auto link = ctl::makeDriveLink(ctx, drive_endpoint);
  ctl::DriveLink& drive = *link;
  const HandshakeInfo hs = drive.connect("hil-bench", std::chrono::milliseconds(2000));
  const double T = static_cast<double>(hs.control_period_ns) * 1e-9;
  const auto law = cfg.law({hs, model, *kinematics, T});
  DriveFeedbackFrame fb;
  WireError err;
  if (drive.receive(fb, err, std::chrono::milliseconds(2000)) != ctl::ReceiveStatus::kFeedback) {
    throw std::runtime_error("no first feedback");
  }
  const int dof = static_cast<int>(hs.joints.size());
  ctl::ReferenceSample ref;  // hold the pose it finds
  ref.q = ctl::jointAngles(fb, hs);
  ref.qd = ref.qdd = ctl::JointVector::Zero(dof);
  law->reset({fb.emulator_time_ns, ref.q, fb});
  const ctl::DriveScaling scaling(hs);
  ctl::JointVector applied = ctl::JointVector::Zero(dof);
  DriveCommandFrame cmd;
  cmd.joint_count = dof;
  cmd.enable = true;
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  ClosedLoop out;
  const auto t0 = Clock::now();
  for (int k = 1; k <= n; ++k) {
    const ctl::JointVector q = ctl::jointAngles(fb, hs);
    const ctl::Measurement m{fb.emulator_time_ns, q, fb};
    (void)scaling.toCommand(law->update({m, ref, applied, 0}), cmd, applied);
    cmd.sequence = static_cast<uint64_t>(k);
    const auto a = Clock::now();
    drive.send(cmd);
    // In realtime the feedback of a period comes whether or not we sent: wait for the
    // one that follows our command.
    do {
      if (drive.receive(fb, err, std::chrono::milliseconds(2000)) !=
          ctl::ReceiveStatus::kFeedback) {
        throw std::runtime_error("feedback lost: " + err.message);
      }
    } while (realtime && fb.sequence < cmd.sequence);
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  cmd.enable = false;
  cmd.sequence = static_cast<uint64_t>(n + 1);
  drive.send(cmd);
  drive.goodbye();
  DriveCodec codec;
  out.request_bytes = codec.encodeCommand(cmd).size();
  out.reply_bytes = codec.encodeFeedback(fb).size();
  out.figures = {n / total, percentiles(rtt)};
  return out;
}

}  // namespace hil::bench
