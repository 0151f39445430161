// Recording, replay and telemetry on the real daemon: a run recorded and replayed bit
// for bit (and a tampered recording caught; one whose config was edited since replayed with
// the recorded config, leaving no file behind), its CSV export, a recording intact after
// SIGTERM in the middle of a run, and two telemetry observers beside a controller.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/net/socket_factory.h"
#include "hil/v3/telemetry.pb.h"
#include "hilctl/recording_reader.h"
#include "scratch.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

// Over both drive transports: ZeroMQ ipc and the co-located fast path.
class Recording : public OverDriveTransports<> {
 protected:
  std::string dir() const {
    const std::string d = scratchPath("recording");
    std::filesystem::create_directories(d);
    return d;
  }
  ChildProcess controller(const std::string& log) {
    return ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kSrc + "/tests/data/short_move.yaml", "--name", "recorded"},
                               log);
  }
};

// Rewrites a recording, passing its header and each entry through `edit`.
template <class Edit>
void rewrite(const std::string& in, const std::string& out, Edit edit) {
  client::RecordingReader r(in);
  std::ofstream o(out, std::ios::binary);
  o.write("HILREC1\n", 8);
  auto put = [&](const v3::RecordingEntry& e) {
    const std::string bytes = e.SerializeAsString();
    uint64_t v = bytes.size();
    do {
      const char c = static_cast<char>((v & 0x7f) | (v > 0x7f ? 0x80 : 0));
      o.put(c);
      v >>= 7;
    } while (v);
    o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  v3::RecordingEntry h;
  *h.mutable_header() = r.header();
  edit(h);
  put(h);
  v3::RecordingEntry e;
  while (r.next(e)) {
    edit(e);
    put(e);
  }
}

// A copy of a recording with the encoder count of joint 2 changed in one period.
void tamper(const std::string& in, const std::string& out, uint64_t at_sequence) {
  rewrite(in, out, [&](v3::RecordingEntry& e) {
    if (e.has_period() && e.period().sequence() == at_sequence) {
      auto* f = e.mutable_period()->mutable_feedback();
      f->set_encoder_counts(1, f->encoder_counts(1) + 1);
    }
  });
}

// A copy of a recording made with the config at `config` (a copy of the recorded one,
// the robot folder beside it), which has since been edited.
void withEditedConfig(const std::string& in, const std::string& out, const std::string& config) {
  client::RecordingReader r(in);
  const auto folder = std::filesystem::path(config).parent_path();
  std::filesystem::create_directories(folder);
  std::filesystem::remove(folder.parent_path() / "robots");
  std::filesystem::create_directory_symlink(kSrc + "/configs/robots",
                                            folder.parent_path() / "robots");
  std::ofstream(config) << r.header().emulator_config_yaml() << "\n# edited after the recording\n";
  rewrite(in, out, [&](v3::RecordingEntry& e) {
    if (e.has_header()) e.mutable_header()->set_emulator_config_path(config);
  });
}

// A copy of a recording without its last `cut_bytes` bytes, as a SIGKILL leaves it.
void cutShort(const std::string& in, const std::string& out, uintmax_t cut_bytes) {
  std::filesystem::copy_file(in, out, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(out, std::filesystem::file_size(in) - cut_bytes);
}

TEST_P(Recording, ARecordedRunReplaysBitIdenticalAndATamperedOrCutOneDoesNot) {
  const std::string d = dir(), rec = d + "/run.hilrec", out = d + "/hilctl.out";
  ASSERT_EQ(hilctl({"record", "start", rec}, out), 0);
  ASSERT_EQ(hilctl({"payload", "2.2"}, out), 0);
  ASSERT_EQ(hilctl({"reset"}, out), 0);
  ASSERT_EQ(
      hilctl({"wrench", "--shape", "sinusoid", "--force", "0,0,-20", "--frequency", "2"}, out), 0);
  ChildProcess c = controller(d + "/controller.log");
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 0);
  ASSERT_EQ(hilctl({"record", "stop"}, out), 0);
  EXPECT_GT(lastJson(out).at("entries").get<int>(), 500);

  ASSERT_EQ(hilctl({"replay", rec, "--out", d + "/replay"}, out), 0) << lastJson(out).dump();
  const auto r = lastJson(out);
  EXPECT_TRUE(r.at("bit_identical").get<bool>());
  EXPECT_GT(r.at("periods").get<int>(), 500);
  EXPECT_EQ(r.at("periods"), r.at("identical"));

  // With its config file edited since, the recorded config is replayed, from a file
  // beside the edited one (for its relative paths) that is gone after the replay.
  const std::string config = d + "/configs/emulator/unit.yaml";
  withEditedConfig(rec, d + "/edited.hilrec", config);
  ASSERT_EQ(hilctl({"replay", d + "/edited.hilrec", "--out", d + "/replay-edited"}, out), 0)
      << lastJson(out).dump();
  EXPECT_TRUE(lastJson(out).at("bit_identical").get<bool>()) << lastJson(out).dump();
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(d + "/configs/emulator"),
                          std::filesystem::directory_iterator()),
            1)
      << "only the edited config is left";

  tamper(rec, d + "/tampered.hilrec", 300);
  EXPECT_EQ(hilctl({"replay", d + "/tampered.hilrec", "--out", d + "/replay2"}, out), 1);
  const auto t = lastJson(out);
  EXPECT_EQ(t.at("first_mismatch"), "encoder 2") << t.dump();
  EXPECT_EQ(t.at("first_mismatch_sequence").get<int>(), 300);

  // A recording cut short: exit 3 and a JSON error (on stderr), unless --allow-truncated.
  cutShort(rec, d + "/cut.hilrec", 5);
  EXPECT_EQ(hilctl({"replay", d + "/cut.hilrec", "--out", d + "/replay3"}, out), 3);
  EXPECT_EQ(lastJson(out).at("error").at("code"), "truncated_recording") << lastJson(out).dump();
  ASSERT_EQ(
      hilctl({"replay", d + "/cut.hilrec", "--allow-truncated", "--out", d + "/replay4"}, out), 0)
      << lastJson(out).dump();
  EXPECT_TRUE(lastJson(out).at("truncated").get<bool>());
  EXPECT_GT(lastJson(out).at("periods").get<int>(), 500);

  ASSERT_EQ(hilctl({"record", "export", rec, "--csv", d + "/run.csv"}, out), 0);
  const auto x = lastJson(out);
  EXPECT_EQ(x.at("periods"), r.at("periods"));
  std::ifstream csv(d + "/run.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("encoder5_counts,status1"), std::string::npos) << header;
  EXPECT_NE(header.find("flange_x_m,flange_y_m,flange_z_m"), std::string::npos) << header;
}

TEST_P(Recording, SurvivesSigtermInTheMiddleOfARun) {
  const std::string d = dir(), rec = d + "/sigterm.hilrec", out = d + "/hilctl.out";
  ASSERT_EQ(hilctl({"record", "start", rec}, out), 0);
  ASSERT_EQ(hilctl({"reset"}, out), 0);
  ChildProcess c = controller(d + "/controller-sigterm.log");
  // Stop the daemon as soon as the run is under way.
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(3000));
  for (int i = 0; i < 500 && s.status().commands_applied < 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  daemon_.signal(SIGTERM);
  ASSERT_EQ(daemon_.wait(std::chrono::seconds(5)).value_or(-1), 0);
  EXPECT_NE(c.wait(std::chrono::seconds(10)).value_or(0), 0);  // its feedback stopped
  client::RecordingReader r(rec);
  v3::RecordingEntry e;
  uint64_t periods = 0, last = 0;
  bool gap = false;
  while (r.next(e)) {
    if (!e.has_period()) continue;
    gap = gap || (last != 0 && e.period().sequence() != last + 1);
    last = e.period().sequence();
    ++periods;
  }
  EXPECT_FALSE(r.truncated());
  EXPECT_FALSE(gap);
  EXPECT_GE(periods, 100u);
}

// SIGKILL gives the daemon no chance to close the file: what was flushed (every 0.5 s)
// is there, and the reader stops cleanly before a partial last entry.
TEST_P(Recording, AfterSigkillTheRecordingReadsUpToItsLastFlush) {
  const std::string d = dir(), rec = d + "/sigkill.hilrec", out = d + "/hilctl.out";
  ASSERT_EQ(hilctl({"record", "start", rec}, out), 0);
  ASSERT_EQ(hilctl({"reset"}, out), 0);
  ChildProcess c = controller(d + "/controller-sigkill.log");
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));  // > one flush interval
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(3000));
  const uint64_t periods_run = s.status().commands_applied;
  daemon_.signal(SIGKILL);
  (void)daemon_.wait(std::chrono::seconds(5));
  client::RecordingReader r(rec);
  v3::RecordingEntry e;
  uint64_t periods = 0;
  while (r.next(e)) periods += e.has_period() ? 1 : 0;
  // The run ended more than a flush interval before the kill, so all of it is on disk.
  EXPECT_EQ(periods, periods_run);
  daemon_ = ChildProcess();  // nothing left to stop
}

TEST_P(Recording, TwoTelemetryObserversFollowAControllerRun) {
  std::atomic<bool> done{false};
  struct Seen {
    uint64_t frames = 0, last = 0;
    bool ordered = true;
  };
  Seen seen[2];
  std::atomic<int> ready{0};
  auto observe = [&](Seen& out) {
    zmq::socket_t sub = net::makeSocket(ctx_, zmq::socket_type::sub, net::telemetryLimits());
    sub.set(zmq::sockopt::subscribe, "");
    sub.connect(telemetry_);
    ++ready;
    zmq::message_t m;
    v3::TelemetryBatch batch;
    while (!done.load()) {
      zmq::pollitem_t item{sub.handle(), 0, ZMQ_POLLIN, 0};
      if (zmq::poll(&item, 1, std::chrono::milliseconds(50)) != 1) continue;
      while (sub.recv(m, zmq::recv_flags::dontwait)) {
        if (!batch.ParseFromArray(m.data(), static_cast<int>(m.size()))) continue;
        for (const v3::PeriodRecord& p : batch.records()) {
          out.ordered = out.ordered && p.sequence() > out.last;
          out.last = p.sequence();
          ++out.frames;
        }
      }
    }
  };
  std::thread a(observe, std::ref(seen[0])), b(observe, std::ref(seen[1]));
  while (ready.load() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // subscriptions settle
  const std::string d = dir();
  ChildProcess c = controller(d + "/controller-observed.log");
  ASSERT_EQ(c.wait(std::chrono::minutes(2)).value_or(-1), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  done = true;
  a.join();
  b.join();
  session::SessionClient s(ctx_, session_, std::chrono::milliseconds(3000));
  v3::SessionRequest req;
  req.mutable_telemetry_snapshot();
  const auto snap = s.call(req).telemetry_snapshot();
  const uint64_t periods = s.status().commands_applied;
  ASSERT_GT(periods, 500u);
  EXPECT_EQ(snap.latest().sequence(), periods);  // a late joiner learns where the stream is
  for (const Seen& o : seen) {
    EXPECT_TRUE(o.ordered);
    EXPECT_EQ(o.last, periods);
    // PUB drops for a slow reader; these two keep up with most of it.
    EXPECT_GT(o.frames, periods / 2) << o.frames << " of " << periods;
  }
}

INSTANTIATE_TEST_SUITE_P(Transports, Recording, ::testing::ValuesIn(kDriveTransports));

}  // namespace
}  // namespace hil::test
