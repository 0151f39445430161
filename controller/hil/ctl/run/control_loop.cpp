#include "hil/ctl/run/control_loop.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/ctl/config/controller_config.h"
#include "hil/ctl/control/disturbance_observer.h"
#include "hil/ctl/control/dual_position_feedback.h"
#include "hil/ctl/control/semi_closed_loop.h"
#include "hil/ctl/drive/drive_client.h"
#include "hil/ctl/drive/joint_angles.h"
#include "hil/ctl/model/dh_kinematics.h"
#include "hil/ctl/model/rigid_body_model.h"
#include "hil/ctl/sensing/tracker_joint_sensor.h"
#include "hil/ctl/trajectory/path_program.h"
#include "hil/net/curve_keys.h"

namespace hil::ctl {
namespace {

struct LogRow {
  int64_t time_ns;
  uint64_t sequence;
  int segment;
  std::array<double, kMaxJoints> q_ref, q_motor, voltage, torque;
  std::array<double, 3> cartesian_ref;
  TrackerFrame t1;  // as the drive interface delivered it this period
  std::array<TrackerFrame, kMaxWorktableTrackers> worktable;
  ProbeFrame probe;
};

void writeTracker(std::ostream& out, const TrackerFrame& t) {
  out << ',' << (t.valid ? 1 : 0) << ',' << t.sample_time_ns;
  for (double v : t.position_m) out << ',' << v;
  for (double v : t.orientation_wxyz) out << ',' << v;
}

void writeLog(const std::string& path, const std::vector<LogRow>& rows, int n) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write log " + path);
  out << "time_ns,sequence,segment";
  for (int i = 1; i <= n; ++i) out << ",q_ref" << i;
  for (int i = 1; i <= n; ++i) out << ",q_motor" << i;
  for (int i = 1; i <= n; ++i) out << ",voltage" << i;
  for (int i = 1; i <= n; ++i) out << ",tau_cmd" << i;  // joint side, N m (T_com)
  out << ",x_ref,y_ref,z_ref";
  // Tracker columns: T1 (flange) and T2-T4 (worktable), base-station frame.
  for (const char* t : {"t1", "t2", "t3", "t4"}) {
    for (const char* c : {"_valid", "_time_ns", "_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) {
      out << ',' << t << c;
    }
  }
  out << ",probe_valid,probe_gap_m\n";
  out.precision(12);
  for (const LogRow& r : rows) {
    out << r.time_ns << ',' << r.sequence << ',' << r.segment;
    for (int i = 0; i < n; ++i) out << ',' << r.q_ref[static_cast<size_t>(i)];
    for (int i = 0; i < n; ++i) out << ',' << r.q_motor[static_cast<size_t>(i)];
    for (int i = 0; i < n; ++i) out << ',' << r.voltage[static_cast<size_t>(i)];
    for (int i = 0; i < n; ++i) out << ',' << r.torque[static_cast<size_t>(i)];
    out << ',' << r.cartesian_ref[0] << ',' << r.cartesian_ref[1] << ',' << r.cartesian_ref[2];
    writeTracker(out, r.t1);
    for (const TrackerFrame& t : r.worktable) writeTracker(out, t);
    out << ',' << (r.probe.valid ? 1 : 0) << ',' << r.probe.gap_m << '\n';
  }
}

// How far the feedback trails the commands (sequence sent - sequence the feedback
// follows): 0 in lockstep on a clean channel, the channel's latency otherwise.
struct LagFigures {
  uint64_t sum = 0, max = 0, cycles = 0;
  void add(uint64_t sent, uint64_t followed) {
    const uint64_t lag = sent > followed ? sent - followed : 0;
    sum += lag;
    max = std::max(max, lag);
    ++cycles;
  }
  double mean() const {
    return cycles ? static_cast<double>(sum) / static_cast<double>(cycles) : 0.0;
  }
};

void writeSummary(const std::string& path, const Plan& plan, const PathProgram& program,
                  const std::vector<LogRow>& rows, uint64_t saturated, uint64_t stale,
                  const LagFigures& lag) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write summary " + path);
  out.precision(12);
  out << "{\"cycles\":" << rows.size() << ",\"saturated_cycles\":" << saturated
      << ",\"tracker_stale_cycles\":" << stale
      << ",\"feedback_lag_periods\":{\"mean\":" << lag.mean() << ",\"max\":" << lag.max
      << "},\"windows\":[";
  for (size_t w = 0; w < plan.windows.size(); ++w) {
    const PlannedWindow& win = plan.windows[w];
    const Segment& s = program.segments[static_cast<size_t>(win.segment)];
    if (w) out << ',';
    out << "{\"tag\":\"" << win.tag << "\",\"segment\":" << win.segment
        << ",\"t_start_ns\":" << rows[win.first_sample].time_ns
        << ",\"t_end_ns\":" << rows[win.last_sample].time_ns << ",\"type\":\""
        << (s.type == Segment::Type::kCircle   ? "circle"
            : s.type == Segment::Type::kLinear ? "linear"
                                               : "dwell")
        << "\",\"center_m\":[" << s.center.x() << ',' << s.center.y() << ',' << s.center.z()
        << "],\"radius_m\":" << s.radius << '}';
  }
  out << "]}\n";
}

std::string faultWordText(uint32_t w) {
  std::string s;
  if (w & fault_bit::kWatchdog) s += "watchdog, ";
  if (w & fault_bit::kDriveFault) s += "drive fault, ";
  if (w & fault_bit::kEstop) s += "emergency stop, ";
  return "fault word " + std::to_string(w) + " (" + (s.empty() ? "?" : s.substr(0, s.size() - 2)) +
         ")";
}

// What the operator needs after a stop: where the arm was and what was last commanded.
std::string lastStates(const DriveFeedbackFrame& fb, const DriveCommandFrame& cmd,
                       const HandshakeInfo& hs, int n) {
  std::ostringstream s;
  s.precision(6);
  s << "  last feedback: sequence " << fb.sequence << " at "
    << static_cast<double>(fb.emulator_time_ns) * 1e-9 << " s, fault word " << fb.fault_word
    << "\n  joint angles (encoders, rad):";
  const JointVector q = jointAngles(fb, hs);
  for (int i = 0; i < n; ++i) s << ' ' << q(i);
  s << "\n  status:";
  for (int i = 0; i < n; ++i) s << ' ' << fb.status[static_cast<size_t>(i)];
  s << "\n  last command: sequence " << cmd.sequence << ", volts:";
  for (int i = 0; i < n; ++i) s << ' ' << cmd.voltage[static_cast<size_t>(i)];
  s << '\n';
  return s.str();
}

class DriveGuard {
 public:
  DriveGuard(DriveClient& c, int n) : client_(c), n_(n) {}
  // Drives off: zero volts, enable false, with the next sequence number.
  void disable(uint64_t sequence) {
    DriveCommandFrame off;
    off.sequence = sequence;
    off.enable = false;
    off.joint_count = n_;
    client_.send(off);
  }
  // Drives off, then the lease ends.
  void release(uint64_t sequence) {
    disable(sequence);
    client_.goodbye();
  }

 private:
  DriveClient& client_;
  int n_;
};

// The drive interface reports latched faults in its handshake: they stay until a command
// with fault_reset clears them (after their cause is gone). Only on request.
void clearLatchedFaults(DriveClient& drive, const HandshakeInfo& hs, bool reset, int n,
                        uint64_t& seq, DriveFeedbackFrame& fb, std::chrono::milliseconds timeout) {
  if (!reset) {
    drive.goodbye();
    throw std::runtime_error(
        "the drive interface has latched faults: " + faultWordText(hs.fault_word) +
        "; once their cause is gone, run again with --fault-reset");
  }
  DriveCommandFrame c;
  c.joint_count = n;
  c.fault_reset = true;  // drives stay disabled: enable comes with the program
  WireError err;
  for (int k = 0; k < 100 && fb.fault_word != 0; ++k) {
    c.sequence = ++seq;
    if (!drive.send(c) || drive.receive(fb, err, timeout) != ReceiveStatus::kFeedback) {
      throw std::runtime_error("no feedback to the fault reset: " + err.message);
    }
  }
  if (fb.fault_word != 0) {
    drive.goodbye();
    throw std::runtime_error("fault reset refused: " + faultWordText(fb.fault_word) +
                             " is still latched (its cause persists)");
  }
  std::fprintf(stderr, "hil-controller: latched %s cleared by a fault reset\n",
               faultWordText(hs.fault_word).c_str());
}

}  // namespace

int runController(const RunOptions& opt) {
  ControllerConfig cfg = loadControllerConfig(opt.config_path, opt.tracker_calibration);
  if (opt.dpf_tau_s > 0.0) cfg.dpf_tau_s = opt.dpf_tau_s;
  const PathProgram program = loadProgram(opt.program_path);
  const int n = static_cast<int>(cfg.robot.dof());
  const RigidBodyModel model(cfg.robot);
  const DhKinematics kin(cfg.dh, cfg.tool);
  const PaperIk ik(kin);

  zmq::context_t ctx(1);
  DriveClient drive(ctx, opt.drive_endpoint, net::curveClient(opt.curve_key, opt.server_key));
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(cfg.feedback_timeout_s * 1e3));
  const HandshakeInfo hs = drive.connect(opt.name, timeout);
  if (static_cast<int>(hs.joints.size()) != n) {
    throw std::runtime_error("the drive reports " + std::to_string(hs.joints.size()) +
                             " joints, the controller's robot has " + std::to_string(n));
  }
  const double T = static_cast<double>(hs.control_period_ns) * 1e-9;
  DriveFeedbackFrame fb;
  WireError err;
  if (drive.receive(fb, err, timeout) != ReceiveStatus::kFeedback) {
    throw std::runtime_error("no first feedback after the handshake: " + err.message);
  }

  DriveGuard guard(drive, n);
  uint64_t seq = 0;
  if (hs.fault_word != 0) clearLatchedFaults(drive, hs, opt.fault_reset, n, seq, fb, timeout);
  // The tracker-fed laws need a first tracker sample before anything moves: wait for it
  // with the drives disabled (its latency plus one sample period, normally).
  TrackerJointSensor tracker(cfg.tracker_calibration, cfg.t1_in_flange, ik, n);
  if (cfg.usesTracker()) {
    const int max_wait = 200;
    int waited = 0;
    while (tracker.update(fb.emulator_time_ns, fb.tracker, jointAngles(fb, hs)) !=
           TrackerGapStatus::kNewSample) {
      if (++waited > max_wait) {
        throw std::runtime_error("no usable tracker sample within " + std::to_string(max_wait) +
                                 " periods (is T1 tracked, and the calibration right?)");
      }
      guard.disable(++seq);
      if (drive.receive(fb, err, timeout) != ReceiveStatus::kFeedback) {
        throw std::runtime_error("feedback lost while waiting for the tracker: " + err.message);
      }
    }
  }

  // Where is the arm? The encoders see the motors; under self-weight the links hang
  // G/k below them (the same estimate the feedforward uses), or the tracker says.
  const JointVector q_motor0 = jointAngles(fb, hs);
  JointVector q_link0 = q_motor0;
  if (cfg.usesTracker()) {
    q_link0 = tracker.jointAngles();
  } else if (cfg.loop.deflection_compensation) {
    for (int it = 0; it < 3; ++it) {
      const JointVector g = model.gravityTorque(q_link0);
      for (int i = 0; i < n; ++i)
        q_link0(i) = q_motor0(i) - g(i) / cfg.gains[static_cast<size_t>(i)].stiffness;
    }
  }
  const Plan plan = planProgram(program, kin, ik, q_link0, cfg.profiler_samples, T);

  std::vector<double> gears;
  for (const auto& j : hs.joints) gears.push_back(j.gear_ratio);
  SemiClosedLoop law(model, cfg.gains, gears, cfg.loop, T);
  law.reset(q_motor0);
  // DOB-DPF: the DOB's disturbance torque over the joint stiffness is the deflection the
  // encoders cannot see (x_int - x_ext of eq. 2); the DPF filter feeds it to the loop.
  const ControllerConfig::Law law_kind = cfg.law;
  std::vector<double> rotor;
  for (int i = 0; i < n; ++i) {
    rotor.push_back(cfg.gains[static_cast<size_t>(i)].rotor_inertia *
                    gears[static_cast<size_t>(i)] * gears[static_cast<size_t>(i)]);
  }
  DisturbanceObserver dob(model, rotor, cfg.dob_cutoff_hz, T);
  dob.reset(q_motor0);
  DualPositionFeedback dpf(n, cfg.dpf_tau_s, T);
  if (cfg.usesTracker()) dpf.reset(tracker.gap());
  JointVector torque_command = JointVector::Zero(n), deflection = JointVector::Zero(n);
  JointVector held_correction =
      cfg.usesTracker() ? JointVector(tracker.gap()) : JointVector::Zero(n);
  const auto stale_ns = static_cast<int64_t>(cfg.tracker_stale_s * 1e9);
  bool tracker_stale = false;
  uint64_t stale_periods = 0;

  std::vector<LogRow> rows(plan.samples.size());
  uint64_t saturated = 0;
  LagFigures lag;
  size_t done = 0;  // cycles with their feedback
  DriveCommandFrame cmd;
  try {
    cmd.joint_count = n;
    cmd.enable = true;
    JointVector q_prev = q_motor0;
    int64_t t_prev = fb.emulator_time_ns;
    for (size_t k = 0; k < plan.samples.size(); ++k) {
      const ReferenceSample& ref = plan.samples[k];
      const JointVector q_m = jointAngles(fb, hs);
      // Over the time between the frames: in realtime a late controller skips frames.
      const double dt = std::max(T, static_cast<double>(fb.emulator_time_ns - t_prev) * 1e-9);
      t_prev = fb.emulator_time_ns;
      for (int i = 0; i < n; ++i) {
        if (std::abs(q_m(i) - q_prev(i)) > cfg.max_joint_speed_rad_s * dt) {
          throw std::runtime_error("joint " + std::to_string(i + 1) + " encoder moved " +
                                   std::to_string(q_m(i) - q_prev(i)) + " rad in " +
                                   std::to_string(dt * 1e3) +
                                   " ms, beyond limits.max_joint_speed_rad_s (an encoder jump?)");
        }
        if (std::abs(ref.q(i) - q_m(i)) > cfg.max_following_error_rad) {
          throw std::runtime_error("joint " + std::to_string(i + 1) + " following error " +
                                   std::to_string(ref.q(i) - q_m(i)) +
                                   " rad beyond limits.max_following_error_rad");
        }
      }
      q_prev = q_m;
      const JointVector* correction = nullptr;
      switch (law_kind) {
        case ControllerConfig::Law::kConventional:
          break;
        case ControllerConfig::Law::kDobDpf: {
          const JointVector& t_d = dob.update(torque_command, q_m);
          for (int i = 0; i < n; ++i)
            deflection(i) = t_d(i) / cfg.gains[static_cast<size_t>(i)].stiffness;
          correction = &dpf.update(deflection);
          break;
        }
        case ControllerConfig::Law::kTrackerDpf:
        case ControllerConfig::Law::kFullyClosed: {
          (void)tracker.update(fb.emulator_time_ns, fb.tracker, q_m);
          const bool stale = tracker.stale(fb.emulator_time_ns, stale_ns);
          if (stale != tracker_stale) {
            // Said once per episode: the cycle does not print otherwise.
            std::fprintf(
                stderr,
                stale ? "hil-controller: tracker stale at %.3f s: semi-closed loop, "
                        "holding the last correction\n"
                      : "hil-controller: tracker back at %.3f s: %s again\n",
                static_cast<double>(fb.emulator_time_ns) * 1e-9,
                law_kind == ControllerConfig::Law::kFullyClosed ? "fully closed loop" : "DPF");
            tracker_stale = stale;
          }
          if (stale) {
            ++stale_periods;  // the semi-closed loop, with the correction it last had
          } else {
            held_correction = law_kind == ControllerConfig::Law::kFullyClosed
                                  ? tracker.gap()
                                  : dpf.update(tracker.gap());
          }
          correction = &held_correction;
          break;
        }
      }
      const JointVector& tau = law.update({&ref.q, &ref.qd, &ref.qdd}, q_m, correction);
      bool sat = false;
      for (int i = 0; i < n; ++i) {
        const auto& j = hs.joints[static_cast<size_t>(i)];
        double v = tau(i) / (j.gear_ratio * j.rated_torque_nm) * j.voltage_limit_v;
        if (std::abs(v) > j.voltage_limit_v) {
          v = std::copysign(j.voltage_limit_v, v);
          sat = true;
        }
        cmd.voltage[static_cast<size_t>(i)] = v;
        // T_com of eq. 1: the torque this voltage commands, as the drive will take it.
        torque_command(i) = v / j.voltage_limit_v * j.rated_torque_nm * j.gear_ratio;
      }
      saturated += sat ? 1 : 0;
      cmd.sequence = ++seq;
      cmd.controller_time_ns = static_cast<int64_t>(k) * hs.control_period_ns;
      LogRow& row = rows[k];
      row.time_ns = fb.emulator_time_ns;
      row.sequence = seq;
      row.segment = ref.segment;
      for (int i = 0; i < n; ++i) {
        const auto u = static_cast<size_t>(i);
        row.q_ref[u] = ref.q(i);
        row.q_motor[u] = q_m(i);
        row.voltage[u] = cmd.voltage[u];
        row.torque[u] = torque_command(i);
      }
      row.cartesian_ref = {ref.cartesian.x(), ref.cartesian.y(), ref.cartesian.z()};
      row.t1 = fb.tracker;
      row.worktable = fb.worktable;
      row.probe = fb.probe;
      if (!drive.send(cmd)) throw std::runtime_error("drive endpoint does not accept commands");

      switch (drive.receive(fb, err, timeout)) {
        case ReceiveStatus::kFeedback:
          break;
        case ReceiveStatus::kTimeout:
          throw std::runtime_error("feedback lost: nothing for " + std::to_string(timeout.count()) +
                                   " ms after command " + std::to_string(seq));
        case ReceiveStatus::kError:
          throw std::runtime_error(std::string("drive error (") + toString(err.code) +
                                   ") after command " + std::to_string(seq) + ": " + err.message);
      }
      done = k + 1;
      lag.add(seq, fb.sequence);
      if (fb.fault_word != 0) {
        throw std::runtime_error("the drive interface reports " + faultWordText(fb.fault_word));
      }
      for (int i = 0; i < n; ++i) {
        if (fb.status[static_cast<size_t>(i)] &
            (status_bit::kWatchdog | status_bit::kFault | status_bit::kEstop)) {
          throw std::runtime_error("drive " + std::to_string(i + 1) + " reports a fault (status " +
                                   std::to_string(fb.status[static_cast<size_t>(i)]) + ")");
        }
      }
    }
  } catch (const std::exception& e) {
    guard.release(++seq);  // drives off before anything else
    // Nothing recorded is lost: the cycles run so far, and the last states.
    std::fprintf(stderr, "hil-controller: drives disabled: %s\n%s", e.what(),
                 lastStates(fb, cmd, hs, n).c_str());
    rows.resize(done);
    if (!opt.log_csv.empty()) writeLog(opt.log_csv, rows, n);
    throw;
  } catch (...) {
    guard.release(++seq);  // whatever it was: drives off first
    throw;
  }
  guard.disable(++seq);
  (void)drive.receive(fb, err, timeout);
  drive.goodbye();

  if (!opt.log_csv.empty()) writeLog(opt.log_csv, rows, n);
  if (!opt.summary_json.empty()) {
    writeSummary(opt.summary_json, plan, program, rows, saturated, stale_periods, lag);
  }
  std::fprintf(stderr,
               "hil-controller: %zu cycles, %llu saturated, %llu with a stale tracker, feedback "
               "lag %.2f periods mean, %llu max\n",
               rows.size(), static_cast<unsigned long long>(saturated),
               static_cast<unsigned long long>(stale_periods), lag.mean(),
               static_cast<unsigned long long>(lag.max));
  return 0;
}

}  // namespace hil::ctl
