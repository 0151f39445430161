// hil-bridge-bench: the bridge loop's overhead per period, everything but the back end's
// I/O: the drive server receiving and decoding a command, validating and latching it,
// HardwareDrive's period (watchdog, fault word, outputs, feedback frame) on a back end
// whose calls return at once, the feedback encoded and handed to the transport, the
// session channel looked at and the event log checked: BridgeCycle::period, the loop's
// body. The
// transport is an in-process one (the socket's cost is the transport's, measured by
// hil-bench's lockstep ping-pong). Prints a Markdown section for bench/RESULTS.md.
#include <sys/utsname.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "hil/bridge/bridge_cycle.h"
#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/bridge/io/fake_backend.h"
#include "hil/drive/drive_server.h"
#include "hil/drive/loop_clock.h"
#include "hil/session/session_channel.h"
#include "hil/wire/channel_header.h"

namespace {

using namespace hil;

// A back end that does no I/O: what is left is the loop's own cost.
class NullBackend : public bridge::IoBackend {
 public:
  explicit NullBackend(int joints) : joints_(joints) {}
  std::string describe() const override { return "null"; }
  int jointCount() const override { return joints_; }
  bool readInputs(bridge::IoInputs& in) override {
    ++in.counts[0];
    return true;
  }
  bool writeVoltage(int, double) override { return true; }
  bool writeEnable(int, bool) override { return true; }
  bool writeBrake(int, bool) override { return true; }
  const char* lastError() const override { return ""; }

 private:
  int joints_;
};

// One command waiting per period, the replies counted.
class QueueTransport : public drive::DriveTransport {
 public:
  void push(std::span<const uint8_t> bytes) {
    body_.assign(bytes.begin(), bytes.end());
    waiting_ = true;
  }
  bool receive(drive::Incoming& m, bool) override {
    if (!waiting_) return false;
    waiting_ = false;
    m.peer = {{id_, sizeof id_}, false};
    m.header = channelHeader(Channel::kDrive);
    m.body = {body_.data(), body_.size()};
    return true;
  }
  drive::SendStatus send(const drive::Peer&, std::span<const uint8_t> bytes) override {
    sent_bytes_ += bytes.size();
    return drive::SendStatus::kSent;
  }
  size_t sentBytes() const { return sent_bytes_; }

 private:
  uint8_t id_[5] = {0, 1, 2, 3, 4};
  std::vector<uint8_t> body_;
  bool waiting_ = false;
  size_t sent_bytes_ = 0;
};

// `periods` periods through the server over `io`; ns per period (commands encoded
// beforehand: they are the controller's cost).
double timePeriods(const bridge::BridgeConfig& config, bridge::IoBackend& io, int periods) {
  bridge::HardwareDrive drive(config, io);
  QueueTransport transport;
  drive::DriveServer server(transport, drive, "bridge");
  drive::EventLog events(5, "hil-bridge");
  server.setEventLog(&events);
  zmq::context_t ctx(1);
  session::SessionChannel session(ctx, "inproc://bridge-bench");  // no client: looked at only
  std::FILE* log = std::tmpfile();
  bridge::BridgeCycle cycle(server, drive, session, events, log ? log : stderr);
  DriveCodec client;
  HelloInfo hello;
  hello.client_name = "bench";
  transport.push(client.encodeHello(hello));
  server.drain();
  const int n = static_cast<int>(config.joints.size());
  std::vector<std::vector<uint8_t>> commands;
  for (int k = 0; k < periods; ++k) {
    DriveCommandFrame c;
    c.sequence = static_cast<uint64_t>(k + 1);
    c.enable = true;
    c.joint_count = n;
    for (int j = 0; j < n; ++j) c.voltage[static_cast<size_t>(j)] = 0.5 * std::sin(0.01 * k + j);
    const auto bytes = client.encodeCommand(c);
    commands.emplace_back(bytes.begin(), bytes.end());
  }
  const int64_t start = drive::monotonicNs();
  for (int k = 0; k < periods; ++k) {
    transport.push(commands[static_cast<size_t>(k)]);
    cycle.period(0);  // the slack is over at once: no request would be served
  }
  const int64_t ns = drive::monotonicNs() - start;
  if (log) std::fclose(log);
  if (!drive.enabled() || transport.sentBytes() == 0) std::fprintf(stderr, "bench: drives off?\n");
  return static_cast<double>(ns) / periods;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const bridge::BridgeConfig config =
      bridge::loadBridgeConfig(std::string(HIL_SOURCE_DIR) + "/configs/bridge/fake.yaml");
  constexpr int kPeriods = 20000, kRounds = 7;
  std::vector<double> loop, plant;
  for (int r = 0; r < kRounds; ++r) {
    NullBackend null_io(static_cast<int>(config.joints.size()));
    loop.push_back(timePeriods(config, null_io, kPeriods));
    bridge::FakeBackend fake_io(config);
    plant.push_back(timePeriods(config, fake_io, kPeriods));
  }
  utsname u{};
  uname(&u);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::gmtime(&now));
  const double loop_us = median(loop) * 1e-3;
  std::printf(
      "\n## hil-bridge loop overhead\n\n"
      "`build/bin/hil-bridge-bench` (bench/bridge_overhead.cpp), %s %s, %s UTC: %d rounds of "
      "%d periods of the 5-joint fake.yaml configuration. Per period: the drive server "
      "takes one command (decode, lease check, validation, latch), HardwareDrive runs the "
      "period (watchdog, fault word, a voltage write per joint, feedback frame), the feedback "
      "is encoded and handed to an in-process transport, the session channel is looked at and "
      "the event log checked (BridgeCycle::period, the loop's body). The back end is one whose "
      "calls "
      "return at once (null), and, for comparison, the fake back end's plant.\n\n"
      "| back end | per period, median (us) | min / max of the rounds (us) | target |\n"
      "|---|---|---|---|\n"
      "| null: the loop's own overhead | %.2f | %.2f / %.2f | < 20 us: %s |\n"
      "| fake plant (10 substeps per joint) | %.2f | %.2f / %.2f | |\n",
      u.sysname, u.release, date, kRounds, kPeriods, loop_us,
      *std::min_element(loop.begin(), loop.end()) * 1e-3,
      *std::max_element(loop.begin(), loop.end()) * 1e-3, loop_us < 20.0 ? "met" : "MISSED",
      median(plant) * 1e-3, *std::min_element(plant.begin(), plant.end()) * 1e-3,
      *std::max_element(plant.begin(), plant.end()) * 1e-3);
  return loop_us < 20.0 ? 0 : 1;
}
