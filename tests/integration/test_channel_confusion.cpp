// Channels that cannot be confused (docs/PROTOCOL.md): every drive message sent to the
// session endpoint and every session request sent to the drive endpoint, with their own
// channel's header frame and without any (as a client of protocol 2 sends them), is
// refused with a typed error that names the channel, and changes nothing, over ipc:// and
// tcp://, while a controller holds the lease throughout: its cycles stay consecutive.
// The programs say the same: hil-controller pointed at the session endpoint, hilctl at
// the drive endpoint.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/v3/drive.pb.h"
#include "hil/v3/session.pb.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;

// Every message type of a channel's envelope (its oneof), each with its defaults, as the
// envelope's bytes.
template <typename Envelope>
std::vector<std::pair<std::string, std::string>> everyMessage() {
  std::vector<std::pair<std::string, std::string>> out;
  const google::protobuf::OneofDescriptor* oneof = Envelope::descriptor()->oneof_decl(0);
  for (int k = 0; k < oneof->field_count(); ++k) {
    Envelope e;
    const google::protobuf::FieldDescriptor* f = oneof->field(k);
    e.GetReflection()->MutableMessage(&e, f);
    if constexpr (std::is_same_v<Envelope, v3::SessionRequest>) e.set_request_id(100 + k);
    out.emplace_back(std::string(f->name()), e.SerializeAsString());
  }
  return out;
}

struct Reply {
  std::string header;
  std::string body;
};

class ChannelConfusion : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    dir_ = scratchPath("channels");
    std::filesystem::create_directories(dir_);
    if (std::string(GetParam()) == "tcp") {
      const int port = 20000 + static_cast<int>(getpid() % 5000) * 2;
      drive_ = "tcp://127.0.0.1:" + std::to_string(port);
      session_ = "tcp://127.0.0.1:" + std::to_string(port + 1);
    } else {
      drive_ = uniqueEndpoint("drive");
      session_ = uniqueEndpoint("session");
    }
    log_ = dir_ + "/emulator.log";
    daemon_ = ChildProcess::start({kBin + "/hil-emulator", "--drive", drive_, "--session", session_,
                                   "--telemetry", uniqueEndpoint("telemetry")},
                                  log_);
    ASSERT_TRUE(sessionAnswers(ctx_, session_)) << slurp(log_);
  }
  void TearDown() override {
    if (daemon_.pid() > 0) {
      EXPECT_EQ(daemon_.stop(), 0);
    }
  }
  // One message to `endpoint` with `header` (empty: one frame); its reply.
  Reply exchange(const std::string& endpoint, const std::string& header, const std::string& body) {
    zmq::socket_t s = net::makeSocket(ctx_, zmq::socket_type::dealer, net::sessionLimits());
    s.set(zmq::sockopt::rcvtimeo, 5000);
    s.connect(endpoint);
    if (!header.empty()) s.send(zmq::buffer(header), zmq::send_flags::sndmore);
    s.send(zmq::buffer(body));
    zmq::message_t h, b;
    if (!net::receiveOnChannel(s, h, b)) return {"(no reply)", ""};
    return {h.to_string(), b.to_string()};
  }

  // Every controller message on the session endpoint, with the drive channel's header
  // and without one; `tried` counts the exchanges.
  void expectControllerMessagesRefusedOnSession(int& tried) {
    const std::string drive_header(kDriveHeader), session_header(kSessionHeader);
    for (const auto& [name, bytes] : everyMessage<v3::ControllerMessage>()) {
      // With the drive channel's header: refused WRONG_CHANNEL, in the session's words.
      Reply r = exchange(session_, drive_header, bytes);
      EXPECT_EQ(r.header, session_header) << name;
      v3::SessionReply rep;
      ASSERT_TRUE(rep.ParseFromString(r.body)) << name;
      EXPECT_EQ(rep.error().code(), v3::ERROR_CODE_WRONG_CHANNEL) << name;
      EXPECT_NE(rep.error().message().find("session endpoint"), std::string::npos)
          << rep.error().message();
      // Without a header (protocol 2's Goodbye, 1a00, decoded as a reset): refused, and the
      // reply comes without one, so that such a client can read it.
      r = exchange(session_, "", bytes);
      EXPECT_EQ(r.header, "") << name;
      ASSERT_TRUE(rep.ParseFromString(r.body)) << name;
      EXPECT_EQ(rep.error().code(), v3::ERROR_CODE_PROTOCOL_VERSION) << name;
      tried += 2;
    }
  }
  // Every session request on the drive endpoint, with the session channel's header and
  // without one.
  void expectSessionRequestsRefusedOnDrive(int& tried) {
    const std::string drive_header(kDriveHeader), session_header(kSessionHeader);
    for (const auto& [name, bytes] : everyMessage<v3::SessionRequest>()) {
      for (const std::string& header : {session_header, std::string()}) {
        const Reply r = exchange(drive_, header, bytes);
        EXPECT_EQ(r.header, header.empty() ? "" : drive_header) << name;
        v3::EmulatorMessage rep;
        ASSERT_TRUE(rep.ParseFromString(r.body)) << name << ": " << r.header;
        ASSERT_TRUE(rep.has_error()) << name;
        EXPECT_EQ(rep.error().code(),
                  header.empty() ? v3::ERROR_CODE_PROTOCOL_VERSION : v3::ERROR_CODE_WRONG_CHANNEL)
            << name << ": " << rep.error().message();
        EXPECT_NE(rep.error().message().find("drive endpoint"), std::string::npos)
            << rep.error().message();
        ++tried;
      }
    }
  }

  zmq::context_t ctx_{1};
  std::string dir_, drive_, session_, log_;
  ChildProcess daemon_;
};

// The controller's log: every row one period after the one before, sequence numbers
// without a gap (a reset or a second controller would break both).
void expectConsecutive(const std::string& csv, int64_t period_ns) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  int64_t last_time = -1;
  uint64_t last_seq = 0, rows = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string t, q;
    std::getline(f, t, ',');
    std::getline(f, q, ',');
    const int64_t time_ns = std::stoll(t);
    const uint64_t seq = std::stoull(q);
    if (rows > 0) {
      ASSERT_EQ(time_ns, last_time + period_ns) << "row " << rows << " of " << csv;
      ASSERT_EQ(seq, last_seq + 1) << "row " << rows << " of " << csv;
    }
    last_time = time_ns;
    last_seq = seq;
    ++rows;
  }
  EXPECT_GT(rows, 200u) << csv;
}

TEST_P(ChannelConfusion, NoMessageOfOneChannelIsValidOnTheOtherAndNothingChanges) {
  const std::string program = dir_ + "/hold.yaml";
  std::ofstream(program) << "program:\n  tool_direction: [0, 0, -1]\n  segments:\n"
                            "    - {type: dwell, duration_s: 100000}\n";
  const std::string csv = dir_ + "/holder.csv", out = dir_ + "/holder.out";
  ChildProcess holder =
      ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program", program,
                           "--log", csv, "--name", "holder"},
                          out);
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(5000));
  ASSERT_TRUE(pollUntil([&] { return session.status().commands_applied >= 200; })) << slurp(out);
  const DaemonStatus before = session.status();

  int tried = 0;
  ASSERT_NO_FATAL_FAILURE(expectControllerMessagesRefusedOnSession(tried));
  ASSERT_NO_FATAL_FAILURE(expectSessionRequestsRefusedOnDrive(tried));
  EXPECT_EQ(tried, 2 * 3 + 2 * 13);

  // Nothing changed: the same controller holds the lease, no payload, no recording, no
  // reset in the event log; and its run goes on to its end, every cycle after the last.
  const DaemonStatus after = session.status();
  EXPECT_TRUE(after.controller_connected);
  EXPECT_EQ(after.controller_name, "holder");
  EXPECT_EQ(after.payload_kg, before.payload_kg);
  EXPECT_FALSE(after.recording);
  EXPECT_GT(after.commands_applied, before.commands_applied);
  for (const auto& e : session.events(0).events) {
    EXPECT_EQ(e.text.find("scenario reset"), std::string::npos) << e.text;
  }
  // It runs until told to stop (however fast this machine is): then its log is whole.
  holder.signal(SIGINT);
  ASSERT_EQ(holder.wait(std::chrono::minutes(2)).value_or(-1), 130) << slurp(out);
  expectConsecutive(csv, after.control_period_ns);
}

TEST_P(ChannelConfusion, TheProgramsPointedAtTheOtherEndpointSaySoAndChangeNothing) {
  const std::string out = dir_ + "/wrong.out";
  const int code = ChildProcess::start({kBin + "/hil-controller", "--drive", session_, "--program",
                                        HIL_TEST_DATA "/short_move.yaml"},
                                       out)
                       .wait(std::chrono::minutes(1))
                       .value_or(-1);
  EXPECT_EQ(code, 1) << slurp(out);
  EXPECT_NE(slurp(out).find(session_ + " is a session endpoint, not a drive endpoint"),
            std::string::npos)
      << slurp(out);
  const std::string ctl = dir_ + "/hilctl.out";
  EXPECT_NE(ChildProcess::start({kBin + "/hilctl", "--emulator", drive_, "reset"}, ctl)
                .wait(std::chrono::minutes(1))
                .value_or(-1),
            0);
  EXPECT_NE(slurp(ctl).find(drive_ + " is a drive endpoint, not a session endpoint"),
            std::string::npos)
      << slurp(ctl);
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(5000));
  const DaemonStatus st = session.status();
  EXPECT_EQ(st.step, 0u);  // nothing ran, nothing was reset
  EXPECT_FALSE(st.controller_connected);
}

INSTANTIATE_TEST_SUITE_P(Endpoints, ChannelConfusion, ::testing::Values("ipc", "tcp"));

}  // namespace
}  // namespace hil::test
