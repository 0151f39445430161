#include "hilctl/recording_tools.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <zmq.hpp>

#include "hil/log/controller_log_columns.h"
#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_client.h"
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
  if (a.drive_time_ns != b.drive_time_ns) return "drive time";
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

// The recorded config: the file at its path if that still holds the same text; else the
// recorded text, written beside it (its relative paths, e.g. the URDF, stay valid) for the
// replay's daemon and removed when the replay ends.
class ReplayConfig {
 public:
  ReplayConfig(const v3::RecordingHeader& h, const std::string& work_dir)
      : path_(h.emulator_config_path()) {
    std::ifstream in(path_);
    std::stringstream s;
    s << in.rdbuf();
    if (in && s.str() == h.emulator_config_yaml()) return;
    const auto dir = std::filesystem::path(path_).parent_path();
    if (!std::filesystem::is_directory(dir)) {
      throw std::runtime_error("the recording's config folder " + dir.string() +
                               " is gone; its relative paths cannot be resolved");
    }
    path_ = (dir / (".replay-" + std::filesystem::path(work_dir).filename().string() + ".yaml"))
                .string();
    written_ = true;
    std::ofstream(path_) << h.emulator_config_yaml();
  }
  ~ReplayConfig() {
    std::error_code ec;
    if (written_) std::filesystem::remove(path_, ec);
  }
  ReplayConfig(const ReplayConfig&) = delete;
  ReplayConfig& operator=(const ReplayConfig&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool written_ = false;
};

class ReplayDrive {
 public:
  ReplayDrive(zmq::context_t& ctx, const std::string& endpoint, const std::string& name)
      : socket_(net::makeSocket(ctx, zmq::socket_type::dealer, net::driveLimits())) {
    net::connectOrThrow(socket_, endpoint, "drive");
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
    if (!net::sendOnChannel(socket_, Channel::kDrive, bytes, zmq::send_flags::none)) {
      throw std::runtime_error("replay: the drive endpoint does not accept messages");
    }
  }
  EmulatorMessageKind receive(DriveFeedbackFrame& fb) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, std::chrono::milliseconds(5000)) != 1) {
      throw std::runtime_error("replay: the daemon did not answer within 5 s");
    }
    zmq::message_t header, m;
    (void)net::receiveOnChannel(socket_, header, m);
    if (net::checkReplyHeader(Channel::kDrive, header) != HeaderCheck::kOk) {
      return EmulatorMessageKind::kInvalid;
    }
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
void writeExportHeader(const v3::RecordingHeader& h, int joints, std::ostream& out) {
  const bool digital = h.command_interface() == v3::COMMAND_INTERFACE_DIGITAL_TORQUE;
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
  v3::RecordingEntry e;
  int n = -1;
  const bool digital = r.header().command_interface() == v3::COMMAND_INTERFACE_DIGITAL_TORQUE;
  while (r.next(e)) {
    if (e.has_drive()) ++res.drive_events;
    if (e.has_session()) ++res.session_events;
    if (!e.has_period()) continue;
    const v3::PeriodRecord& p = e.period();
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

namespace {

// Feeds a recording's entries to a private daemon, one by one: its session events, from
// a reset or a snapshot on its drive traffic, and every period's command, comparing the
// feedback with the recorded one.
class Replayer {
 public:
  Replayer(const std::string& recording, PrivateDaemon& daemon, zmq::context_t& ctx,
           session::SessionClient& session)
      : recording_(recording), daemon_(daemon), ctx_(ctx), session_(session) {}

  void entry(const v3::RecordingEntry& e) {
    if (skip_next_) {
      skip_next_ = false;
      // In the snapshot already; a Goodbye still ends our lease (the same drives-off).
      if (!(e.has_drive() && e.drive().kind() == v3::DriveEvent::KIND_GOODBYE)) return;
    }
    if (e.has_session()) return sessionEvent(e.session());
    if (e.has_snapshot()) return restore(e.snapshot());
    if (e.has_drive()) return driveEvent(e.drive());
    if (e.has_period()) period(e.period());
  }
  void finish() {
    if (drive_) drive_->send(drive_->codec().encodeGoodbye());
  }
  ReplayResult& result() { return res_; }

 private:
  void sessionEvent(const v3::SessionEvent& s) {
    v3::SessionRequest req;
    if (!req.ParseFromString(s.request())) {
      throw std::runtime_error(recording_ + ": a session event does not parse");
    }
    // Every change the recorded emulator carried out, in order (a payload set before the
    // reset stays attached through it).
    if (req.has_reset()) started_ = true;
    if (!s.ok()) return;
    session_.call(req);  // throws if the replayed emulator refuses what the recorded one did
  }

  // The state where the part begins, on a lease of our own (a Hello after the restore
  // would turn the drives off again).
  void restore(const v3::EmulatorSnapshot& snap) {
    releaseDrive();
    drive_ = std::make_unique<ReplayDrive>(ctx_, daemon_.driveEndpoint(), "replay");
    v3::SessionRequest req;
    req.mutable_restore_snapshot()->set_state(snap.state());
    try {
      session_.call(req);
    } catch (const std::exception& e) {
      throw std::runtime_error(recording_ + ": its snapshot at step " +
                               std::to_string(snap.step()) + " does not restore: " + e.what());
    }
    started_ = true;
    skip_next_ = snap.includes_next_entry();
    res_.restored_from_snapshot = true;
    res_.snapshot_step = snap.step();
  }

  void driveEvent(const v3::DriveEvent& d) {
    if (!started_) return;
    if (d.kind() == v3::DriveEvent::KIND_HELLO) {
      releaseDrive();
      drive_ = std::make_unique<ReplayDrive>(ctx_, daemon_.driveEndpoint(), d.client_name());
    } else if (d.kind() == v3::DriveEvent::KIND_GOODBYE && drive_) {
      releaseDrive();
    } else if (d.kind() == v3::DriveEvent::KIND_REJECTED && drive_) {
      drive_->send({reinterpret_cast<const uint8_t*>(d.raw().data()), d.raw().size()});
      (void)drive_->receive(got_);  // the typed error
    }
  }

  void period(const v3::PeriodRecord& p) {
    if (!started_) {
      ++res_.skipped_before_reset;
      return;
    }
    // A part of a rotated recording may hold a reset under a controller whose hello is in
    // an earlier part: its commands come on a lease of our own.
    if (!drive_) drive_ = std::make_unique<ReplayDrive>(ctx_, daemon_.driveEndpoint(), "replay");
    // What the controller sent; the drive channel's faults act on it again, the same way.
    const v3::DriveCommand& sent = p.command_received() ? p.received() : p.command();
    if (!fromProto(sent, cmd_, err_) || !fromProto(p.feedback(), want_, err_)) {
      throw std::runtime_error(recording_ + ": period " + std::to_string(p.sequence()) + ": " +
                               err_.message);
    }
    drive_->send(drive_->codec().encodeCommand(cmd_));
    ++res_.periods;
    const EmulatorMessageKind kind = drive_->receive(got_);
    const std::string diff =
        kind == EmulatorMessageKind::kFeedback ? difference(got_, want_) : "no feedback";
    if (diff.empty()) {
      ++res_.identical;
    } else if (res_.first_mismatch.empty()) {
      res_.first_mismatch = diff;
      res_.first_mismatch_sequence = p.sequence();
    }
  }

  // Lets go of the lease and waits until the daemon has: a command after the Goodbye, on
  // the same socket, is answered with an error only once the Goodbye was served (a Hello
  // on another socket could overtake it otherwise). A lease the daemon already ended
  // (watchdog, restart) answers the same way.
  void releaseDrive() {
    if (!drive_) return;
    drive_->send(drive_->codec().encodeGoodbye());
    drive_->send(drive_->codec().encodeCommand(DriveCommandFrame{}));
    (void)drive_->receive(got_);
    drive_.reset();
  }

  const std::string& recording_;
  PrivateDaemon& daemon_;
  zmq::context_t& ctx_;
  session::SessionClient& session_;
  ReplayResult res_;
  bool started_ = false;    // from the first reset or snapshot on, the state is known
  bool skip_next_ = false;  // the entry the snapshot already holds
  std::unique_ptr<ReplayDrive> drive_;
  DriveFeedbackFrame got_, want_;
  DriveCommandFrame cmd_;
  WireError err_;
};

}  // namespace

ReplayResult replay(const std::string& recording, const std::string& bin_dir,
                    const std::string& work_dir) {
  RecordingReader r(recording);
  const v3::RecordingHeader& h = r.header();
  if (h.timing_mode() != v3::TIMING_MODE_LOCKSTEP) {
    throw std::runtime_error("replay needs a lockstep recording (" + recording +
                             " was recorded in realtime)");
  }
  std::filesystem::create_directories(work_dir);
  std::vector<std::string> extra{"--timing", "lockstep"};
  if (h.watchdog_periods() > 0) {
    extra.insert(extra.end(), {"--watchdog-periods", std::to_string(h.watchdog_periods())});
  }
  // ZeroMQ ipc: ReplayDrive is a raw DEALER (it resends rejected commands byte for byte).
  const ReplayConfig config(h, work_dir);  // outlives the daemon
  PrivateDaemon daemon(bin_dir + "/hil-emulator", config.path(), work_dir + "/replay-emulator.log",
                       extra, PrivateDrive::kIpc);
  zmq::context_t ctx(1);
  session::SessionClient session(ctx, daemon.sessionEndpoint(), std::chrono::milliseconds(5000));
  session.setPayload(h.payload_kg());

  Replayer replayer(recording, daemon, ctx, session);
  replayer.result().part = h.part();
  replayer.result().first_step = h.first_step();
  v3::RecordingEntry e;
  while (r.next(e)) replayer.entry(e);
  replayer.finish();
  replayer.result().truncated = r.truncated();
  return replayer.result();
}

}  // namespace hil::client
