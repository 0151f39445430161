// The sockets the factory makes survive a peer that floods them and disconnects. With
// ZMTP heartbeats on, libzmq 4.3.4 aborts the process in that case (issue #4364).
#include <gtest/gtest.h>

#include <thread>
#include <zmq.hpp>

#include "hil/net/socket_factory.h"
#include "scratch.h"

namespace hil::net {
namespace {

TEST(SocketFactory, APeerThatFloodsAFullQueueAndDisconnectsDoesNotAbortTheProcess) {
  zmq::context_t ctx(1);
  zmq::socket_t server = makeSocket(ctx, zmq::socket_type::router, sessionLimits());
  const std::string ep = "ipc://" + hil::test::scratchPath("flood");
  bindOrThrow(server, ep, "test", Security{});
  {
    SocketLimits deep;
    deep.high_water_mark = 1000;
    zmq::socket_t flood = makeSocket(ctx, zmq::socket_type::dealer, deep);
    flood.connect(ep);
    const std::string body(100000, 'x');
    int sent = 0;
    for (int i = 0; i < 200; ++i)
      sent += flood.send(zmq::buffer(body), zmq::send_flags::dontwait) ? 1 : 0;
    EXPECT_GT(sent, 4 + 10) << "more than the server's queue holds";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }  // gone with its data in the server's full queue
  // Past the heartbeat interval libzmq 4.3.4 would assert on (1 s).
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  zmq::message_t m;
  int got = 0;
  while (server.recv(m, zmq::recv_flags::dontwait)) ++got;
  EXPECT_GT(got, 0) << "the server still reads what arrived";
}

}  // namespace
}  // namespace hil::net
