#include "zmq_baseline.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>
#include <zmq.hpp>

#include "hil/net/dealer_frames.h"
#include "hil/net/socket_factory.h"
#include "hil/wire/drive_codec.h"

namespace hil::bench {

namespace {

class MinimalClient {
 public:
  explicit MinimalClient(const std::string& drive)
      : socket_(net::makeSocket(ctx_, zmq::socket_type::dealer, net::driveLimits())) {
    socket_.set(zmq::sockopt::sndtimeo, 2000);
    socket_.set(zmq::sockopt::rcvtimeo, 2000);
    socket_.connect(drive);
  }
  void send(std::span<const uint8_t> bytes) {
    if (!net::sendOnChannel(socket_, Channel::kDrive, bytes, zmq::send_flags::none)) {
      throw std::runtime_error("minimal ZeroMQ client: the drive endpoint accepts nothing");
    }
  }
  void receive(EmulatorMessageKind want) {
    WireError error;
    if (!net::receiveOnChannel(socket_, header_, msg_) ||
        net::checkReplyHeader(Channel::kDrive, header_) != HeaderCheck::kOk ||
        codec_.decodeEmulatorMessage(msg_.data(), msg_.size(), feedback_, handshake_, error) !=
            want) {
      throw std::runtime_error("minimal ZeroMQ client: no reply, or not the one expected " +
                               error.message);
    }
  }
  void goodbye() {
    send(codec_.encodeGoodbye());
    socket_.set(zmq::sockopt::linger, 200);
  }
  DriveCodec codec_;
  DriveFeedbackFrame feedback_;
  HandshakeInfo handshake_;

 private:
  zmq::context_t ctx_{1};
  zmq::socket_t socket_;
  zmq::message_t header_, msg_;
};

}  // namespace

LoopFigures minimalZmqLoop(const std::string& drive, int n) {
  MinimalClient c(drive);
  HelloInfo hello;
  hello.client_name = "hil-bench minimal C++";
  c.send(c.codec_.encodeHello(hello));
  c.receive(EmulatorMessageKind::kHandshake);
  c.receive(EmulatorMessageKind::kFeedback);  // the frame that follows the handshake
  DriveCommandFrame cmd;
  cmd.joint_count = static_cast<int>(c.handshake_.joints.size());
  std::vector<double> rtt;
  rtt.reserve(static_cast<size_t>(n));
  const auto t0 = Clock::now();
  for (int k = 1; k <= n; ++k) {
    cmd.sequence = static_cast<uint64_t>(k);
    cmd.controller_time_ns = int64_t{k} * c.handshake_.control_period_ns;
    const auto a = Clock::now();
    c.send(c.codec_.encodeCommand(cmd));
    c.receive(EmulatorMessageKind::kFeedback);
    if (c.feedback_.sequence != cmd.sequence) {
      throw std::runtime_error("minimal ZeroMQ client: feedback of command " +
                               std::to_string(c.feedback_.sequence) + " after command " +
                               std::to_string(k) + " (not lockstep)");
    }
    rtt.push_back(seconds(Clock::now() - a) * 1e6);
  }
  const double total = seconds(Clock::now() - t0);
  c.goodbye();
  return {n / total, percentiles(rtt)};
}

double minimalPyzmqLoop(const std::string& drive, int n) {
  const std::string out = "/tmp/hil-bench-" + std::to_string(getpid()) + "-pyzmq.txt";
  auto py = ChildProcess::start(
      {"/usr/bin/python3", kSrc + "/bench/zmq_baseline.py", "--drive", drive, "--cycles",
       std::to_string(n), "--modules", executableDir() + "/../python"},
      out);
  const auto code = py.wait(std::chrono::minutes(10));
  std::ifstream in(out);
  std::string word;
  double rate = 0;
  while (in >> word) {
    if (word == "cycles_per_s") in >> rate;
  }
  std::remove(out.c_str());
  if (code != 0 || rate <= 0) {
    std::fprintf(stderr, "hil-bench: the pyzmq baseline did not run (exit %d)\n",
                 code.value_or(-1));
    return 0;
  }
  return rate;
}

ZmqBaseline zmqBaseline(const std::string& drive, int n) {
  ZmqBaseline b;
  b.cpp = minimalZmqLoop(drive, n);
  b.py = minimalPyzmqLoop(drive, n);
  return b;
}

}  // namespace hil::bench
