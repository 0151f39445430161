// Session clients cannot stall the control loop or make the daemon hold unbounded memory:
// a real hil-controller runs its program while ten clients pipeline the heaviest reads
// they may send and three more queue requests without ever reading their replies.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <thread>

#include "await_output.h"
#include "daemon_fixture.h"
#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/v3/session.pb.h"
#include "raw_drive_peer.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

long residentKb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::string groundTruthRequest(uint64_t id) {
  v3::SessionRequest r;
  r.set_request_id(id);
  r.mutable_ground_truth()->set_history(true);
  r.mutable_ground_truth()->set_max_samples(100000);  // more than any page holds
  return r.SerializeAsString();
}

// Keeps `depth` ground-truth requests in flight and reads every reply, until `stop`.
void pipeline(zmq::context_t& ctx, const std::string& endpoint, std::atomic<bool>& stop,
              std::atomic<uint64_t>& replies, std::atomic<uint64_t>& max_samples) {
  zmq::socket_t s = net::makeSocket(ctx, zmq::socket_type::dealer, net::sessionLimits());
  s.set(zmq::sockopt::rcvtimeo, 200);
  s.set(zmq::sockopt::sndtimeo, 200);
  s.connect(endpoint);
  uint64_t id = 0;
  int in_flight = 0;
  while (!stop.load()) {
    while (in_flight < 4 && net::sendOnChannel(s, Channel::kSession, groundTruthRequest(++id),
                                               zmq::send_flags::none)) {
      ++in_flight;
    }
    zmq::message_t header, m;
    if (!net::receiveOnChannel(s, header, m)) {
      in_flight = 0;  // a reply was dropped: start a fresh window
      continue;
    }
    --in_flight;
    v3::SessionReply rep;
    if (rep.ParseFromArray(m.data(), static_cast<int>(m.size())) && rep.has_ground_truth()) {
      replies.fetch_add(1);
      const auto n = static_cast<uint64_t>(rep.ground_truth().samples_size());
      if (n > max_samples.load()) max_samples.store(n);
    }
  }
}

// Over both drive transports: the loop that the session load must not stall waits on the
// drive channel differently over shm:// (its rings and socket) than over ZeroMQ.
class SessionLoad : public OverDriveTransports<> {
 protected:
  // Three clients that will queue heavy requests and never read (with queues of their
  // own as deep as they like).
  std::vector<zmq::socket_t> silentClients() {
    net::SocketLimits deep;
    deep.high_water_mark = 1000;
    deep.max_message_bytes = 16 << 20;
    std::vector<zmq::socket_t> silent;
    for (int c = 0; c < 3; ++c) {
      silent.push_back(net::makeSocket(ctx_, zmq::socket_type::dealer, deep));
      silent.back().set(zmq::sockopt::sndtimeo, 1000);
      silent.back().set(zmq::sockopt::rcvhwm, 1);  // replies back up into the daemon
      silent.back().connect(session_);
    }
    return silent;
  }
};

// 100 heavy requests from each of the silent clients.
void queueHeavyRequests(std::vector<zmq::socket_t>& silent) {
  for (int k = 0; k < 100; ++k) {
    for (auto& s : silent) {
      (void)net::sendOnChannel(s, Channel::kSession, groundTruthRequest(static_cast<uint64_t>(k)),
                               zmq::send_flags::none);
    }
  }
}

TEST_P(SessionLoad, AControllerRunsWhileClientsPipelineHeavyReadsAndOthersNeverRead) {
  session::SessionClient session(ctx_, session_);
  session.reset();
  // Ground truth to page: a first run fills the history.
  const std::string log = scratchPath("isolation.log");
  auto run = [&] {
    return ChildProcess::start({kBin + "/hil-controller", "--drive", drive_, "--program",
                                kSrc + "/configs/experiments/circle.yaml"},
                               log)
        .wait(std::chrono::minutes(3))
        .value_or(-1);
  };
  ASSERT_EQ(run(), 0) << slurp(log);
  const long rss_before = residentKb(daemon_.pid());

  // Three clients that queue 100 heavy requests each and never read.
  std::vector<zmq::socket_t> silent = silentClients();
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> replies{0}, max_samples{0};
  std::vector<std::thread> readers;
  for (int c = 0; c < 10; ++c) {
    readers.emplace_back([&] { pipeline(ctx_, session_, stop, replies, max_samples); });
  }
  queueHeavyRequests(silent);
  // With the first run's history whole every reply is a full page, and the silent
  // clients' queues fill at once (after the reset below pages are short for a while: a
  // slow daemon, under ASan, had answered all 300 into the sockets' buffers then).
  ASSERT_TRUE(pollUntil([&] { return session.status().session_replies_dropped > 0; }))
      << "nothing dropped for clients that do not read";
  // The controller's feedback timeout is 1 s: a loop stalled by the clients stops it.
  session.reset();
  const int code = run();
  const long rss_loaded = residentKb(daemon_.pid());
  stop.store(true);
  for (auto& t : readers) t.join();

  EXPECT_EQ(code, 0) << slurp(log);
  EXPECT_EQ(slurp(log).find("feedback lost"), std::string::npos) << slurp(log);
  EXPECT_GT(replies.load(), 100u) << "the reading clients were served meanwhile";
  EXPECT_LE(max_samples.load(), 2000u) << "a page holds at most 2000 samples";
  const auto st = session.status();
  EXPECT_GT(st.session_replies_dropped, 0u) << "nothing built for clients that do not read";
  // Bounded: 4 replies of <= 0.35 MB queued per silent client; before, the daemon held
  // every reply it built (67 MB for these three).
  std::fprintf(stderr, "daemon RSS %ld kB idle, %ld kB under load; %llu replies, %llu dropped\n",
               rss_before, rss_loaded, static_cast<unsigned long long>(replies.load()),
               static_cast<unsigned long long>(st.session_replies_dropped));
#if !defined(__SANITIZE_ADDRESS__)  // ASan's quarantine keeps freed blocks resident
  EXPECT_LT(rss_loaded - rss_before, 30 * 1024);
#endif
}

INSTANTIATE_TEST_SUITE_P(Transports, SessionLoad, ::testing::ValuesIn(kDriveTransports));

class Flood : public OverDriveTransports<> {};

// A client that sends more than the daemon takes in and then vanishes leaves it serving
// (libzmq 4.3.4 aborted on this with heartbeats on: issue #4364). Over shm:// the drive
// flood overwrites its own command ring and the socket's end of file ends it.
TEST_P(Flood, AClientThatFloodsAChannelAndDisconnectsLeavesTheDaemonServing) {
  {  // some history, so that the requests below are slow to answer
    RawDrivePeer peer(ctx_, drive_);
    ASSERT_TRUE(peer.hello("history"));
    DriveFeedbackFrame f;
    WireError e;
    DriveCommandFrame c;
    c.joint_count = 5;
    for (c.sequence = 1; c.sequence <= 3000; ++c.sequence) {
      ASSERT_EQ(peer.step(c, f, e), EmulatorMessageKind::kFeedback);
    }
    peer.goodbye();
  }
  const std::string request = groundTruthRequest(1);
  net::SocketLimits deep;
  deep.high_water_mark = 10000;
  for (const std::string& ep : {session_, drive_}) {
    if (ep == drive_ && shmDrive()) {
      RawDrivePeer flood(ctx_, drive_);
      ASSERT_TRUE(flood.hello("flood")) << flood.refusal();  // only a leased peer has a ring
      for (int i = 0; i < 3000; ++i) flood.sendRaw(request);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    zmq::socket_t flood = net::makeSocket(ctx_, zmq::socket_type::dealer, deep);
    flood.set(zmq::sockopt::rcvhwm, 1);
    flood.connect(ep);
    // Faster than the daemon reads them: its queue for this peer fills up.
    for (int i = 0; i < 3000; ++i) {
      (void)net::sendOnChannel(flood, ep == drive_ ? Channel::kDrive : Channel::kSession, request);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(10000));
  EXPECT_EQ(session.status().joint_count, 5u) << slurp(log_);
}

INSTANTIATE_TEST_SUITE_P(Transports, Flood, ::testing::ValuesIn(kDriveTransports));

// The largest legitimate request (a 100000-sample wrench table, 4 MB) is carried out; a
// bigger one, up to the socket's hard limit, gets RESOURCE_EXHAUSTED (and nothing else
// happens); beyond that limit ZeroMQ ends the connection: no reply, and the daemon goes
// on serving.
TEST_F(DaemonFixture, TheSessionChannelTakesItsLargestRequestAndRefusesBiggerOnesInWords) {
  session::SessionClient session(ctx_, session_, std::chrono::milliseconds(10000));
  v3::WrenchProfile p;
  p.set_shape(v3::WrenchProfile::SHAPE_TABLE);
  for (int i = 0; i < 100000; ++i) {
    auto* s = p.add_table();
    s->set_t_s(1e-3 * i + 1e-7);
    s->mutable_force_n()->set_x(1.0 + i % 7);
    s->mutable_force_n()->set_y(-2.5);
    s->mutable_force_n()->set_z(0.125 * (i % 13));
  }
  v3::SessionRequest r0;
  *r0.mutable_set_wrench()->mutable_profile() = p;
  EXPECT_EQ(session.call(r0).wrench().table_samples(), 100000u);
  const std::string rec = scratchPath("toobig.hilrec");
  v3::SessionRequest r;
  r.mutable_start_recording()->set_path(rec + std::string(6 << 20, 'x'));  // 6 MB
  try {
    session.call(r);
    FAIL() << "a 6 MB request was carried out";
  } catch (const session::SessionRefused& e) {
    EXPECT_EQ(e.code(), ErrorCode::kResourceExhausted) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 5242880"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(session.status().recording);
  zmq::socket_t big = net::makeSocket(ctx_, zmq::socket_type::dealer, net::SocketLimits{});
  big.set(zmq::sockopt::rcvtimeo, 1000);
  big.connect(session_);
  r.set_request_id(7);
  r.mutable_start_recording()->set_path(std::string(9 << 20, 'x'));  // past the hard limit
  ASSERT_TRUE(
      net::sendOnChannel(big, Channel::kSession, r.SerializeAsString(), zmq::send_flags::none));
  zmq::message_t header, m;
  EXPECT_FALSE(net::receiveOnChannel(big, header, m)) << "a 9 MB message was taken";
  EXPECT_EQ(session.status().joint_count, 5u);
}

}  // namespace
}  // namespace hil::test
