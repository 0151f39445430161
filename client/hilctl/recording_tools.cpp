#include "hilctl/recording_tools.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/log/controller_log_columns.h"
#include "hil/net/session_client.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"
#include "hil/wire/drive_convert.h"
#include "hilctl/private_daemon.h"
#include "hilctl/recording_reader.h"

namespace hil::client {
namespace {

bool sameSample(const SensorSample& a, const SensorSample& b) {
  return a.valid == b.valid && a.sample_time_ns == b.sample_time_ns &&
         a.value_count == b.value_count &&
         std::memcmp(a.values.data(), b.values.data(),
                     sizeof(double) * static_cast<size_t>(a.value_count)) == 0;
}

// Bit for bit, field by field (padding bytes are not compared).
std::string difference(const DriveFeedbackFrame& a, const DriveFeedbackFrame& b) {
  if (a.sequence != b.sequence) return "sequence";
  if (a.emulator_time_ns != b.emulator_time_ns) return "emulator time";
  if (a.joint_count != b.joint_count) return "joint count";
  for (int i = 0; i < a.joint_count; ++i) {
    const auto k = static_cast<size_t>(i);
    if (a.encoder_counts[k] != b.encoder_counts[k]) return "encoder " + std::to_string(i + 1);
    if (a.status[k] != b.status[k]) return "status " + std::to_string(i + 1);
  }
  if (a.sensor_count != b.sensor_count) return "sensor count";
  for (int i = 0; i < a.sensor_count; ++i) {
    const auto k = static_cast<size_t>(i);
    if (!sameSample(a.sensors[k], b.sensors[k])) return "sensor " + std::to_string(i + 1);
  }
  if (a.fault_word != b.fault_word) return "fault word";
  return {};
}

// The recorded config if the file at its path still holds the same text; else the
// recorded text, written beside it (its relative paths, e.g. the URDF, stay valid).
std::string configFor(const v1::RecordingHeader& h, const std::string& work_dir) {
  std::ifstream in(h.emulator_config_path());
  std::stringstream s;
  s << in.rdbuf();
  if (in && s.str() == h.emulator_config_yaml()) return h.emulator_config_path();
  const auto dir = std::filesystem::path(h.emulator_config_path()).parent_path();
  if (!std::filesystem::is_directory(dir)) {
    throw std::runtime_error("the recording's config folder " + dir.string() +
                             " is gone; its relative paths cannot be resolved");
  }
  const auto path =
      dir / (".replay-" + std::filesystem::path(work_dir).filename().string() + ".yaml");
  std::ofstream(path) << h.emulator_config_yaml();
  return path.string();
}

class ReplayDrive {
 public:
  ReplayDrive(zmq::context_t& ctx, const std::string& endpoint, const std::string& name)
      : socket_(net::makeSocket(ctx, zmq::socket_type::dealer, net::driveLimits())) {
    socket_.connect(endpoint);
    HelloInfo h;
    h.client_name = name;
    send(codec_.encodeHello(h));
    DriveFeedbackFrame fb;
    if (receive(fb) != EmulatorMessageKind::kHandshake) {
      throw std::runtime_error("replay: no handshake for '" + name + "'");
    }
    if (receive(fb) != EmulatorMessageKind::kFeedback) {
      throw std::runtime_error("replay: no first feedback for '" + name + "'");
    }
  }
  void send(std::span<const uint8_t> bytes) {
    if (!socket_.send(zmq::const_buffer(bytes.data(), bytes.size()), zmq::send_flags::none)) {
      throw std::runtime_error("replay: the drive endpoint does not accept messages");
    }
  }
  EmulatorMessageKind receive(DriveFeedbackFrame& fb) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(5000)) != 1) {
      throw std::runtime_error("replay: the daemon did not answer within 5 s");
    }
    zmq::message_t m;
    (void)socket_.recv(m);
    return codec_.decodeEmulatorMessage(m.data(), m.size(), fb, handshake_, error_);
  }
  DriveCodec& codec() { return codec_; }

 private:
  zmq::socket_t socket_;
  DriveCodec codec_;
  HandshakeInfo handshake_;
  WireError error_;
};

// The export's columns; units as in the controller log (hil/log/controller_log_columns.h).
void writeExportHeader(const v1::RecordingHeader& h, int joints, std::ostream& out) {
  const bool digital = h.command_interface() == v1::COMMAND_INTERFACE_DIGITAL_TORQUE;
  const log::JointQuantity command = log::commandQuantity(digital);
  const log::JointQuantity columns[] = {{"encoder", "counts"}, {"status", ""}};
  out << "sequence,step,time_ns,command_sequence,enable";
  for (const log::JointQuantity& q : {command, columns[0], columns[1]}) {
    for (int i = 0; i < joints; ++i) out << ',' << log::jointColumn(q, i);
  }
  for (const auto& info : h.sensors()) {
    out << ',' << log::sensorColumn(info.name(), "valid") << ','
        << log::sensorColumn(info.name(), "time_ns");
    for (int k = 0; k < info.channels_size(); ++k) {
      out << ','
          << log::sensorColumn(info.name(), info.channels(k),
                               k < info.units_size() ? info.units(k) : "");
    }
  }
  const log::JointQuantity link{"q", "rad"}, motor{"motor", "rad"};
  for (const log::JointQuantity& q : {link, motor}) {
    for (int i = 0; i < joints; ++i) out << ',' << log::jointColumn(q, i);
  }
  out << ",flange_x_m,flange_y_m,flange_z_m\n";
}

}  // namespace

ExportResult exportCsv(const std::string& recording, const std::string& csv) {
  RecordingReader r(recording);
  std::ofstream out(csv);
  if (!out) throw std::runtime_error("cannot write " + csv);
  out.precision(17);
  ExportResult res;
  v1::RecordingEntry e;
  int n = -1;
  const bool digital = r.header().command_interface() == v1::COMMAND_INTERFACE_DIGITAL_TORQUE;
  while (r.next(e)) {
    if (e.has_drive()) ++res.drive_events;
    if (e.has_session()) ++res.session_events;
    if (!e.has_period()) continue;
    const v1::PeriodRecord& p = e.period();
    if (n < 0) {
      n = p.feedback().encoder_counts_size();
      writeExportHeader(r.header(), n, out);
    }
    const auto& c = p.command();
    const auto& f = p.feedback();
    out << p.sequence() << ',' << p.step() << ',' << f.emulator_time_ns() << ',' << c.sequence()
        << ',' << (c.enable() ? 1 : 0);
    for (int i = 0; i < n; ++i) {
      if (digital) {
        out << ',' << (i < c.torque_permille_size() ? c.torque_permille(i) : 0);
      } else {
        out << ',' << (i < c.voltage_size() ? c.voltage(i) : 0.0);
      }
    }
    for (int i = 0; i < n; ++i) out << ',' << f.encoder_counts(i);
    for (int i = 0; i < n; ++i) out << ',' << f.status(i);
    for (int k = 0; k < r.header().sensors_size(); ++k) {
      const int values = r.header().sensors(k).channels_size();
      if (k >= f.sensors_size()) {  // a frame without its sensors: empty cells
        out << std::string(static_cast<size_t>(values) + 2, ',');
        continue;
      }
      const auto& smp = f.sensors(k);
      out << ',' << (smp.valid() ? 1 : 0) << ',' << smp.sample_time_ns();
      for (int v = 0; v < values; ++v) out << ',' << (v < smp.values_size() ? smp.values(v) : 0.0);
    }
    for (int i = 0; i < n; ++i) out << ',' << p.link_position_rad(i);
    for (int i = 0; i < n; ++i) out << ',' << p.motor_position_rad(i);
    out << ',' << p.flange_position_m().x() << ',' << p.flange_position_m().y() << ','
        << p.flange_position_m().z() << '\n';
    ++res.periods;
  }
  res.truncated = r.truncated();
  if (!out) throw std::runtime_error("cannot write " + csv);
  return res;
}

ReplayResult replay(const std::string& recording, const std::string& bin_dir,
                    const std::string& work_dir) {
  RecordingReader r(recording);
  const v1::RecordingHeader& h = r.header();
  if (h.timing_mode() != v1::TIMING_MODE_LOCKSTEP) {
    throw std::runtime_error("replay needs a lockstep recording (" + recording +
                             " was recorded in realtime)");
  }
  std::filesystem::create_directories(work_dir);
  std::vector<std::string> extra{"--timing", "lockstep"};
  if (h.watchdog_periods() > 0) {
    extra.insert(extra.end(), {"--watchdog-periods", std::to_string(h.watchdog_periods())});
  }
  // ZeroMQ ipc: ReplayDrive is a raw DEALER (it resends rejected commands byte for byte).
  PrivateDaemon daemon(bin_dir + "/hil-emulator", configFor(h, work_dir),
                       work_dir + "/replay-emulator.log", extra, PrivateDrive::kIpc);
  zmq::context_t ctx(1);
  net::SessionClient session(ctx, daemon.sessionEndpoint(), std::chrono::milliseconds(5000));
  session.setPayload(h.payload_kg());

  ReplayResult res;
  res.part = h.part();
  res.first_step = h.first_step();
  bool started = false;  // from the first reset on, the state is known
  std::unique_ptr<ReplayDrive> drive;
  v1::RecordingEntry e;
  DriveFeedbackFrame got, want;
  DriveCommandFrame cmd;
  WireError err;
  while (r.next(e)) {
    if (e.has_session()) {
      v1::SessionRequest req;
      if (!req.ParseFromString(e.session().request())) {
        throw std::runtime_error(recording + ": a session event does not parse");
      }
      // Every change the recorded emulator carried out, in order (a payload set before the
      // reset stays attached through it).
      if (req.has_reset()) started = true;
      if (!e.session().ok()) continue;
      session.call(req);  // throws if the replayed emulator refuses what the recorded one did
      continue;
    }
    if (e.has_drive()) {
      if (!started) continue;
      const auto& d = e.drive();
      if (d.kind() == v1::DriveEvent::KIND_HELLO) {
        drive = std::make_unique<ReplayDrive>(ctx, daemon.driveEndpoint(), d.client_name());
      } else if (d.kind() == v1::DriveEvent::KIND_GOODBYE && drive) {
        drive->send(drive->codec().encodeGoodbye());
        drive.reset();
      } else if (d.kind() == v1::DriveEvent::KIND_REJECTED && drive) {
        drive->send({reinterpret_cast<const uint8_t*>(d.raw().data()), d.raw().size()});
        (void)drive->receive(got);  // the typed error
      }
      continue;
    }
    if (!e.has_period()) continue;
    if (!started) {
      ++res.skipped_before_reset;
      continue;
    }
    // A part of a rotated recording may hold a reset under a controller whose hello is in
    // an earlier part: its commands come on a lease of our own.
    if (!drive) drive = std::make_unique<ReplayDrive>(ctx, daemon.driveEndpoint(), "replay");
    const v1::PeriodRecord& p = e.period();
    // What the controller sent; the drive channel's faults act on it again, the same way.
    const v1::DriveCommand& sent = p.command_received() ? p.received() : p.command();
    if (!fromProto(sent, cmd, err) || !fromProto(p.feedback(), want, err)) {
      throw std::runtime_error(recording + ": period " + std::to_string(p.sequence()) + ": " +
                               err.message);
    }
    drive->send(drive->codec().encodeCommand(cmd));
    ++res.periods;
    const EmulatorMessageKind kind = drive->receive(got);
    const std::string diff =
        kind == EmulatorMessageKind::kFeedback ? difference(got, want) : "no feedback";
    if (diff.empty()) {
      ++res.identical;
    } else if (res.first_mismatch.empty()) {
      res.first_mismatch = diff;
      res.first_mismatch_sequence = p.sequence();
    }
  }
  if (drive) drive->send(drive->codec().encodeGoodbye());
  res.truncated = r.truncated();
  return res;
}

}  // namespace hil::client
