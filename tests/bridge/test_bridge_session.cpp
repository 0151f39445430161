// hil-bridge's session handler without sockets: status says what the drives do (server
// kind, periods, fault word, watchdog, I/O errors), the event log is returned numbered,
// and every request only an emulator serves is refused UNIMPLEMENTED with its name.
#include <gtest/gtest.h>

#include "bridge_test_support.h"
#include "hil/bridge/bridge_session.h"
#include "hil/bridge/hardware_drive.h"
#include "hil/drive/drive_server.h"
#include "hil/session/request_convert.h"

namespace hil::bridge::test {
namespace {

class NoTransport : public drive::DriveTransport {
 public:
  bool receive(drive::Incoming&, bool) override { return false; }
  drive::SendStatus send(const drive::Peer&, std::span<const uint8_t>) override {
    return drive::SendStatus::kSent;
  }
};

class BridgeSessionTest : public ::testing::Test {
 protected:
  // Through the session channel's conversions, as a client's request would come.
  v3::SessionReply execute(const v3::SessionRequest& request) {
    session::SessionExchange x;
    x.request = session::fromProto(request);
    service_.execute(x);
    v3::SessionReply reply;
    session::toProto(x.reply, &reply);
    return reply;
  }
  BridgeConfig config_ = fakeConfig("fake.yaml");
  FakeBackend io_{config_};
  HardwareDrive drive_{config_, io_};
  NoTransport transport_;
  drive::DriveServer server_{transport_, drive_, "bridge"};
  drive::EventLog events_{5, "hil-bridge"};
  BridgeLoopStats stats_;
  session::SessionCounters counters_;
  BridgeSession service_{config_, drive_, server_, events_, stats_, counters_};
};

TEST_F(BridgeSessionTest, StatusSaysItIsABridgeWithItsPeriodsFaultWordAndLoopFigures) {
  for (int k = 0; k < 3; ++k) drive_.advance();
  io_.pressEstop(true);
  drive_.advance();
  stats_.late_periods = 2;
  stats_.drive_endpoint = "ipc:///tmp/x";
  v3::SessionRequest r;
  r.mutable_status();
  const v3::StatusReply s = execute(r).status();
  EXPECT_EQ(s.server_kind(), v3::SERVER_KIND_BRIDGE);
  EXPECT_EQ(s.robot_name(), "dobdpf_5dof");
  EXPECT_EQ(s.joint_count(), 5u);
  EXPECT_EQ(s.timing_mode(), v3::TIMING_MODE_REALTIME);
  EXPECT_EQ(s.step(), 4u);
  EXPECT_EQ(s.emulator_time_ns(), 4 * config_.control_period_ns);
  EXPECT_EQ(s.fault_word(), fault_bit::kEstop);
  EXPECT_EQ(s.late_periods(), 2u);
  EXPECT_EQ(s.watchdog_periods(), 20u);
  EXPECT_EQ(s.drive_endpoint(), "ipc:///tmp/x");
  EXPECT_EQ(s.drive_interface(), "fake plant");
  EXPECT_FALSE(s.controller_connected());
  EXPECT_FALSE(s.drives_enabled());
}

TEST_F(BridgeSessionTest, EventsAreReturnedAfterTheSequenceAsked) {
  events_.post(drive::EventKind::kLeaseGranted, 1, "ctl");
  events_.post(drive::EventKind::kFaultLatched, 5, {}, fault_bit::kEstop);
  v3::SessionRequest r;
  r.mutable_events()->set_after_sequence(1);
  const v3::EventsReply e = execute(r).events();
  ASSERT_EQ(e.events_size(), 1);
  EXPECT_EQ(e.events(0).sequence(), 2u);
  EXPECT_EQ(e.events(0).step(), 5u);
  EXPECT_EQ(e.events(0).text(), "fault latched: fault word 0x00000004 (step 5)");
  EXPECT_EQ(e.last_sequence(), 2u);
}

TEST_F(BridgeSessionTest, EveryRequestOnlyAnEmulatorServesIsRefusedUnimplementedByName) {
  const auto* oneof = v3::SessionRequest::descriptor()->FindOneofByName("request");
  ASSERT_NE(oneof, nullptr);
  int refused = 0;
  for (int i = 0; i < oneof->field_count(); ++i) {
    const auto* field = oneof->field(i);
    if (field->name() == "status" || field->name() == "events") continue;
    v3::SessionRequest r;
    r.GetReflection()->MutableMessage(&r, field);  // sets the oneof to this request
    const v3::SessionReply rep = execute(r);
    ASSERT_TRUE(rep.has_error()) << field->name();
    EXPECT_EQ(rep.error().code(), v3::ERROR_CODE_UNIMPLEMENTED) << field->name();
    EXPECT_EQ(rep.error().message().rfind(field->name() + " is not served by a bridge", 0), 0u)
        << rep.error().message();
    ++refused;
  }
  EXPECT_EQ(refused, oneof->field_count() - 2);
  EXPECT_GE(refused, 10);  // reset, payload, truth, wrench, probe, recordings, scenario, ...
  const v3::SessionReply none = execute(v3::SessionRequest{});
  EXPECT_EQ(none.error().code(), v3::ERROR_CODE_UNKNOWN_MESSAGE);
}

}  // namespace
}  // namespace hil::bridge::test
