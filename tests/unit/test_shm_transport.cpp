// The co-located drive transport (shm://): endpoint parsing, the admission rule, the ring's
// newest-wins and gap accounting, and the real server and client over the real socket and
// segment: lockstep round trips, refusals (endpoint in use, another user, a lease held),
// and either side's death.
#include <gtest/gtest.h>

#include <sched.h>

#include <chrono>
#include <initializer_list>
#include <thread>
#include <vector>

#include "hil/drive/loop_clock.h"
#include "hil/drive/shm_endpoint.h"
#include "hil/drive/shm_ring.h"
#include "hil/sdk/shm_drive_link.h"
#include "shm_pair.h"

namespace hil {
namespace {

using namespace std::chrono_literals;

TEST(ShmEndpoint, ParsesNameSpinAndAllowList) {
  const auto e = drive::parseShmEndpoint("shm://arm-1.drive?spin_us=50&allow_uid=1001,1002");
  EXPECT_EQ(e.name, "arm-1.drive");
  EXPECT_EQ(e.spin_ns, 50'000);
  EXPECT_EQ(e.allow_uids, (std::vector<uid_t>{1001, 1002}));
  const auto plain = drive::parseShmEndpoint("shm://x");
  EXPECT_EQ(plain.spin_ns, 0);
  EXPECT_TRUE(plain.allow_uids.empty());
  EXPECT_TRUE(drive::isShmEndpoint("shm://x"));
  EXPECT_FALSE(drive::isShmEndpoint("ipc:///tmp/x"));
}

TEST(ShmEndpoint, RefusesBadNamesAndOptionsNamingThem) {
  for (const char* bad : {"shm://", "shm://a/b", "shm://x?spin_us=fast", "shm://x?spin=5",
                          "shm://x?allow_uid=1,,2"}) {
    try {
      drive::parseShmEndpoint(bad);
      ADD_FAILURE() << bad << " parsed";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(ShmEndpoint, AdmitsTheOwnUserAndTheAllowListOnly) {
  EXPECT_EQ(drive::shmPeerRefusal(1000, 1000, {}), "");
  EXPECT_EQ(drive::shmPeerRefusal(1001, 1000, {1001}), "");
  const std::string why = drive::shmPeerRefusal(1002, 1000, {1001});
  EXPECT_NE(why.find("user 1002 may not lease"), std::string::npos) << why;
  EXPECT_NE(why.find("allow_uid=1002"), std::string::npos) << why;
}

// A ring on the heap, as zeroed as a fresh memfd.
std::unique_ptr<drive::ShmRing> freshRing() {
  auto r = std::make_unique<drive::ShmRing>();
  std::memset(static_cast<void*>(r.get()), 0, sizeof(drive::ShmRing));
  return r;
}

TEST(ShmRing, DeliversInOrderAndShowsTheGapWhenLapped) {
  auto ring = freshRing();
  drive::ShmCursor cursor;
  std::vector<uint8_t> out(drive::kShmMaxMessage);
  auto put = [&](uint8_t v) { drive::shmWrite(*ring, std::vector<uint8_t>{v, v}); };
  EXPECT_EQ(drive::shmRead(*ring, cursor, out, false), -1);
  put(1);
  put(2);
  ASSERT_EQ(drive::shmRead(*ring, cursor, out, false), 2);
  EXPECT_EQ(out[0], 1);
  ASSERT_EQ(drive::shmRead(*ring, cursor, out, false), 2);
  EXPECT_EQ(out[0], 2);
  EXPECT_EQ(cursor.skipped, 0u);
  // A reader that does not read: ten more written into four slots. It resumes at the
  // oldest still safe (10 - 4 + 2 = 8th of them), and the gap is counted.
  for (uint8_t v = 3; v <= 12; ++v) put(v);
  ASSERT_EQ(drive::shmRead(*ring, cursor, out, false), 2);
  EXPECT_EQ(out[0], 10);
  EXPECT_EQ(cursor.skipped, 7u);
  ASSERT_EQ(drive::shmRead(*ring, cursor, out, true), 2);  // newest: 12, 11 skipped
  EXPECT_EQ(out[0], 12);
  EXPECT_EQ(cursor.skipped, 8u);
  EXPECT_EQ(drive::shmRead(*ring, cursor, out, true), -1);
}

TEST(ShmRing, AWaitEndsAtTheDeadlineOrWhenAMessageComes) {
  auto ring = freshRing();
  drive::ShmCursor cursor;
  drive::ShmSpinner sleep_at_once;
  EXPECT_FALSE(drive::shmWait(*ring, cursor, drive::monotonicNs() + 2'000'000, sleep_at_once));
  std::thread writer([&] {
    std::this_thread::sleep_for(5ms);
    drive::shmWrite(*ring, std::vector<uint8_t>{7});
  });
  EXPECT_TRUE(drive::shmWait(*ring, cursor, drive::monotonicNs() + 10'000'000'000, sleep_at_once));
  writer.join();
}

// A ping-pong of `n` one-byte messages between a server thread (echo, never moves) and
// the calling thread (client), each spinning up to a second; the server thread runs on
// `server_cpus`, the client starts on `client_start` and then may use `client_cpus`.
struct PingPong {
  drive::ShmSpinner client{1'000'000'000, true};
  drive::ShmSpinner server{1'000'000'000, false};
  int client_cpu_at_end = -1;
};

cpu_set_t cpus(std::initializer_list<int> list) {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c : list) CPU_SET(c, &set);
  return set;
}

PingPong pingPong(int n, const cpu_set_t& server_cpus, const cpu_set_t& client_start,
                  const cpu_set_t& client_cpus) {
  auto to_server = freshRing(), to_client = freshRing();
  PingPong out;
  const cpu_set_t own = [] {
    cpu_set_t s;
    sched_getaffinity(0, sizeof s, &s);
    return s;
  }();
  sched_setaffinity(0, sizeof client_start, &client_start);
  std::thread echo([&] {
    sched_setaffinity(0, sizeof server_cpus, &server_cpus);
    drive::ShmCursor cursor;
    std::vector<uint8_t> in(8);
    for (int k = 0; k < n; ++k) {
      if (!drive::shmWait(*to_server, cursor, drive::monotonicNs() + 10'000'000'000, out.server)) {
        return;
      }
      drive::shmRead(*to_server, cursor, in, false);
      drive::shmWrite(*to_client, std::vector<uint8_t>{1});
    }
  });
  sched_setaffinity(0, sizeof client_cpus, &client_cpus);  // still where it was started
  drive::ShmCursor cursor;
  std::vector<uint8_t> in(8);
  for (int k = 0; k < n; ++k) {
    drive::shmWrite(*to_server, std::vector<uint8_t>{2});
    if (!drive::shmWait(*to_client, cursor, drive::monotonicNs() + 10'000'000'000, out.client)) {
      break;
    }
    drive::shmRead(*to_client, cursor, in, false);
  }
  out.client_cpu_at_end = sched_getcpu();
  echo.join();
  sched_setaffinity(0, sizeof own, &own);
  return out;
}

// Two spinners on one CPU: each yields to the other (else a round trip would last a
// scheduler slice), and the client cannot move: there is nowhere to go.
TEST(ShmSpinner, YieldsToAWriterOnItsOwnCpu) {
  const cpu_set_t one = cpus({sched_getcpu()});
  const PingPong p = pingPong(200, one, one, one);
  EXPECT_GT(p.client.yields, 0u);
  EXPECT_GT(p.server.yields, 0u);
  EXPECT_EQ(p.client.moves, 0u);
  EXPECT_EQ(p.server.moves, 0u);
}

// Started on the server's CPU with another one allowed, the client moves there after a
// few turns and stays (the server never moves).
TEST(ShmSpinner, TheClientMovesOffTheServersCpu) {
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  if (CPU_COUNT(&allowed) < 2) GTEST_SKIP() << "one CPU: nowhere to move";
  int a = -1, b = -1;
  for (int c = 0; c < CPU_SETSIZE && b < 0; ++c) {
    if (CPU_ISSET(c, &allowed)) (a < 0 ? a : b) = c;
  }
  const PingPong p = pingPong(2000, cpus({a}), cpus({a}), cpus({a, b}));
  EXPECT_EQ(p.server.moves, 0u);
  // On a loaded host the scheduler may move it first: then it took fewer turns.
  if (p.client.yields >= 4) {
    EXPECT_GE(p.client.moves, 1u) << p.client.yields << " turns";
  }
  EXPECT_EQ(p.client_cpu_at_end, b);
}

// Drives off, zero current: valid in every state.
DriveCommandFrame idleCommand(const HandshakeInfo& hs, uint64_t seq) {
  DriveCommandFrame cmd;
  cmd.joint_count = static_cast<int>(hs.joints.size());
  cmd.interface = hs.command_interface;
  cmd.enable = false;
  cmd.sequence = seq;
  return cmd;
}

TEST(ShmTransport, LockstepRoundTripsAdvanceOnePeriodEach) {
  const std::string ep = test::uniqueShmEndpoint("lockstep");
  test::ShmServer s(ep);
  s.start();
  sdk::ShmDriveLink link(ep);
  const HandshakeInfo hs = link.connect("shm-test", 2000ms);
  EXPECT_EQ(hs.joints.size(), 2u);
  DriveFeedbackFrame fb;
  WireError err;
  ASSERT_EQ(link.receive(fb, err, 2000ms), sdk::ReceiveStatus::kFeedback) << err.message;
  const uint64_t step0 = fb.sequence;
  for (uint64_t k = 1; k <= 200; ++k) {
    ASSERT_TRUE(link.send(idleCommand(hs, k)));
    ASSERT_EQ(link.receive(fb, err, 2000ms), sdk::ReceiveStatus::kFeedback) << err.message;
  }
  EXPECT_EQ(fb.sequence, step0 + 200);
  EXPECT_EQ(link.skippedFeedback(), 0u);
  EXPECT_TRUE(s.server.connected());
  link.goodbye();
  for (int i = 0; i < 200 && s.server.connected(); ++i) std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(s.server.connected());
}

// Realtime: feedback goes out every period whether or not the client reads. A server that
// publishes as fast as it can laps the ring at once; the handshake still arrives (it
// travels with the segment, not through the ring).
TEST(ShmTransport, TheHandshakeSurvivesFeedbackThatLapsTheRing) {
  const std::string ep = test::uniqueShmEndpoint("lapped");
  test::ShmServer s(ep);
  std::thread flood([&] {
    while (!s.stop.load()) {
      s.server.drain(false);
      s.server.publishFeedback();
    }
  });
  sdk::ShmDriveLink link(ep);
  EXPECT_EQ(link.connect("slow reader", 2000ms).joints.size(), 2u);
  DriveFeedbackFrame fb;
  WireError err;
  std::this_thread::sleep_for(5ms);
  EXPECT_EQ(link.receive(fb, err, 2000ms), sdk::ReceiveStatus::kFeedback) << err.message;
  EXPECT_GT(link.skippedFeedback(), 0u) << "the flood did not lap the ring";
  s.stop = true;
  flood.join();
}

TEST(ShmTransport, AnEndpointInUseIsRefusedWithItsHolder) {
  const std::string ep = test::uniqueShmEndpoint("in-use");
  drive::ShmDriveTransport first(ep);
  try {
    drive::ShmDriveTransport second(ep);
    FAIL() << "a second server took " << ep;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(ep + " is in use by pid " + std::to_string(getpid())), std::string::npos)
        << what;
  }
}

TEST(ShmTransport, AnotherUserIsRefusedBeforeAnyMessage) {
  const std::string ep = test::uniqueShmEndpoint("other-user");
  test::ShmServer s(ep, ::getuid() + 1);  // this process is "another user" to it
  s.start();
  sdk::ShmDriveLink link(ep);
  try {
    link.connect("intruder", 2000ms);
    FAIL() << "connected";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("refused the connection: user " +
                                         std::to_string(::getuid()) + " may not lease"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(s.server.connected());
}

TEST(ShmTransport, ASecondControllerIsRefusedTheHeldLease) {
  const std::string ep = test::uniqueShmEndpoint("lease");
  test::ShmServer s(ep);
  s.start();
  sdk::ShmDriveLink first(ep);
  (void)first.connect("first", 2000ms);
  sdk::ShmDriveLink second(ep);
  try {
    // Within the lease's second: the first, silent since, still holds it (a longer try
    // would see its lease lapse and take it, as a restarted controller should).
    second.connect("second", 500ms);
    FAIL() << "the lease was taken over";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lease-held"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'first'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(s.server.controllerName(), "first");
}

TEST(ShmTransport, AControllerThatVanishesFreesTheLease) {
  const std::string ep = test::uniqueShmEndpoint("vanish");
  test::ShmServer s(ep);
  s.start();
  {
    sdk::ShmDriveLink link(ep);
    (void)link.connect("doomed", 2000ms);
    EXPECT_TRUE(s.server.connected());
  }  // closed without a Goodbye, as a killed process's socket is
  for (int i = 0; i < 400 && s.server.connected(); ++i) std::this_thread::sleep_for(5ms);
  EXPECT_FALSE(s.server.connected());
  sdk::ShmDriveLink next(ep);
  EXPECT_NO_THROW((void)next.connect("next", 2000ms));  // no second of idle lease to wait out
}

TEST(ShmTransport, AServerThatVanishesIsAnErrorNotATimeout) {
  const std::string ep = test::uniqueShmEndpoint("server-gone");
  auto s = std::make_unique<test::ShmServer>(ep);
  s->start();
  sdk::ShmDriveLink link(ep);
  (void)link.connect("orphan", 2000ms);
  DriveFeedbackFrame fb;
  WireError err;
  ASSERT_EQ(link.receive(fb, err, 2000ms), sdk::ReceiveStatus::kFeedback);
  s.reset();
  EXPECT_EQ(link.receive(fb, err, 10000ms), sdk::ReceiveStatus::kError);
  EXPECT_EQ(err.code, ErrorCode::kNotConnected);
  EXPECT_NE(err.message.find("closed the connection"), std::string::npos) << err.message;
}

TEST(ShmTransport, NoServerIsAClearError) {
  sdk::ShmDriveLink link(test::uniqueShmEndpoint("nobody"));
  try {
    link.connect("x", 500ms);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no drive server at shm://"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hil
