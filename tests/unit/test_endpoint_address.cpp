// Endpoint strings are classified by the address libzmq binds, not by how they begin.
#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <zmq.hpp>

#include "hil/net/endpoint_address.h"
#include "hil/net/socket_factory.h"

namespace hil::net {
namespace {

// Resolves the names of the table the same way on every machine.
std::vector<std::string> fakeResolver(const std::string& name) {
  if (name == "both.example") return {"127.0.0.1", "::1"};
  if (name == "mixed.example") return {"127.0.0.1", "192.168.1.5"};
  if (name == "lo") return {"127.0.0.1", "::1"};
  if (name == "eth0") return {"192.168.1.5", "fe80::1"};
  return resolveOnThisMachine(name);  // numeric forms
}

struct Row {
  const char* endpoint;
  bool on_loopback;
};

TEST(EndpointAddress, EveryFormLibzmqAcceptsIsClassifiedByTheAddressItBinds) {
  const Row rows[] = {
      {"ipc:///tmp/hil-drive", true},
      {"ipc://@abstract-name", true},
      {"inproc://loop", true},
      {"tcp://127.0.0.1:5555", true},
      {"tcp://127.0.0.1:*", true},
      {"tcp://127.1:5555", true},       // inet_aton's short form
      {"tcp://0x7f000001:5555", true},  // and its hexadecimal one
      {"tcp://2130706433:5555", true},  // and a plain integer
      {"tcp://[::1]:5555", true},
      {"tcp://[::ffff:127.0.0.1]:5555", true},
      {"tcp://lo:5555", true},
      {"tcp://both.example:5555", true},
      {"tcp://0.0.0.0:0;127.0.0.1:5555", true},  // a bind listens on the part after ';'
      {"ws://127.0.0.1:5555/hil", true},
      // The defect: the source part looked like loopback, the bind is on every interface.
      {"tcp://127.0.0.1:0;0.0.0.0:5555", false},
      {"tcp://127.0.0.1:0;*:5555", false},
      {"tcp://*:5555", false},
      {"tcp://0.0.0.0:5555", false},
      {"tcp://0:5555", false},  // inet_aton: 0.0.0.0
      {"tcp://[::]:5555", false},
      {"tcp://[fe80::1%eth0]:5555", false},
      {"tcp://eth0:5555", false},
      {"tcp://192.168.1.20:5555", false},
      {"tcp://127.0.0.1.evil.example:5555", false},
      {"tcp://mixed.example:5555", false},  // one of its addresses is off loopback
      {"tcp://no-such-host.invalid:5555", false},
      {"tcp://127.0.0.1", false},  // no port: not understood
      {"ws://0.0.0.0:5555/hil", false},
      {"udp://127.0.0.1:5555", false},
      {"pgm://eth0;239.192.1.1:5555", false},
      {"127.0.0.1:5555", false},
  };
  for (const Row& r : rows) {
    const EndpointReach reach = classifyEndpoint(r.endpoint, fakeResolver);
    EXPECT_EQ(reach.on_loopback, r.on_loopback) << r.endpoint << ": " << reach.why;
    EXPECT_FALSE(reach.why.empty()) << r.endpoint;
  }
}

TEST(EndpointAddress, TheMachinesOwnInterfacesAreResolved) {
  ifaddrs* list = nullptr;
  ASSERT_EQ(getifaddrs(&list), 0);
  int checked = 0;
  for (const ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    const bool loopback = (i->ifa_flags & IFF_LOOPBACK) != 0;
    const std::string ep = std::string("tcp://") + i->ifa_name + ":5555";
    EXPECT_EQ(isLoopback(ep), loopback) << ep;
    ++checked;
  }
  freeifaddrs(list);
  EXPECT_GE(checked, 1);  // at least lo
}

TEST(EndpointAddress, ABindOffLoopbackWithoutCurveIsUndoneAndRefused) {
  zmq::context_t ctx(1);
  zmq::socket_t s = makeSocket(ctx, zmq::socket_type::router, driveLimits());
  // Even past every check on the string: the bound address is read back.
  try {
    bindOrThrow(s, "tcp://127.0.0.1:0;0.0.0.0:0", "test", Security{});
    FAIL() << "an open bind on every interface was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0.0.0.0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not on loopback"), std::string::npos) << e.what();
  }
  zmq::socket_t ok = makeSocket(ctx, zmq::socket_type::router, driveLimits());
  EXPECT_NO_THROW(bindOrThrow(ok, "tcp://127.0.0.1:0", "test", Security{}));
  EXPECT_NE(ok.get(zmq::sockopt::last_endpoint).find("127.0.0.1"), std::string::npos);
}

TEST(EndpointAddress, AMalformedEndpointIsNamedWithTheFormsThatWork) {
  EXPECT_EQ(endpointFormProblem("ipc:///tmp/hil-drive", "drive", true), "");
  EXPECT_EQ(endpointFormProblem("tcp://127.0.0.1:5555", "drive", true), "");
  EXPECT_EQ(endpointFormProblem("tcp://[::1]:5555", "drive", true), "");
  EXPECT_EQ(endpointFormProblem("tcp://*:*", "drive", true), "");
  EXPECT_EQ(endpointFormProblem("shm://arm", "drive", true), "");
  const std::string no_scheme = endpointFormProblem("/tmp/x", "drive", true);
  EXPECT_NE(no_scheme.find("the drive endpoint '/tmp/x' has no transport"), std::string::npos)
      << no_scheme;
  EXPECT_NE(no_scheme.find("shm://NAME"), std::string::npos) << no_scheme;
  EXPECT_NE(endpointFormProblem("shm://arm", "session", false).find("not one of ours"),
            std::string::npos);
  EXPECT_NE(endpointFormProblem("tcp://127.0.0.1", "drive", true).find("HOST:PORT"),
            std::string::npos);
  EXPECT_NE(endpointFormProblem("ipc://", "drive", true).find("no address"), std::string::npos);

  zmq::context_t ctx(1);
  zmq::socket_t s = makeSocket(ctx, zmq::socket_type::dealer, driveLimits());
  try {
    connectOrThrow(s, "/tmp/x", "session");
    FAIL() << "a connect to a path without a transport was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'/tmp/x'"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("shm://"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::net
