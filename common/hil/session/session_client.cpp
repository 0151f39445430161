#include "hil/session/session_client.h"

#include "hil/net/dealer_frames.h"
#include "hil/net/endpoint_address.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_convert.h"

namespace hil::session {

SessionClient::SessionClient(zmq::context_t& ctx, std::string endpoint,
                             std::chrono::milliseconds timeout, net::Security security)
    : ctx_(ctx), endpoint_(std::move(endpoint)), timeout_(timeout), security_(std::move(security)) {
  connect();
}

void SessionClient::connect() {
  socket_ = net::makeSocket(ctx_, zmq::socket_type::dealer, net::sessionLimits(), security_);
  handshake_ = net::HandshakeWatch(ctx_, socket_, security_.client.has_value());
  net::connectOrThrow(socket_, endpoint_, "session");
}

std::string SessionClient::timeoutText() {
  std::string text = "no reply from the server at " + endpoint_ + " within " +
                     std::to_string(timeout_.count()) + " ms";
  if (const std::string why = handshake_.explain(); !why.empty()) return text + ": " + why;
  return text + " (is hil-emulator or hil-bridge running" +
         (net::isLoopback(endpoint_) && !security_.client ? std::string("?)")
                                                          : ", and does it allow your CURVE key?)");
}

v3::SessionReply SessionClient::call(v3::SessionRequest request) {
  const uint64_t id = next_id_++;
  request.set_request_id(id);
  const std::string bytes = request.SerializeAsString();
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  // A connection ended by a failed security handshake leaves the socket without a pipe
  // (libzmq does not retry a protocol error): wait for room within the request's timeout,
  // so that the timeout can say why.
  zmq::pollitem_t writable{socket_.handle(), 0, ZMQ_POLLOUT, 0};
  if (zmq::poll(&writable, 1, timeout_) == 0 ||
      !net::sendOnChannel(socket_, Channel::kSession, bytes)) {
    const std::string text = timeoutText();
    connect();
    throw SessionTimeout(text);
  }
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (left.count() <= 0 || zmq::poll(&item, 1, left) == 0) {
      const std::string text = timeoutText();
      connect();
      throw SessionTimeout(text);
    }
    zmq::message_t header, msg;
    if (!net::receiveOnChannel(socket_, header, msg, zmq::recv_flags::dontwait)) continue;
    if (const HeaderCheck h = net::checkReplyHeader(Channel::kSession, header);
        h != HeaderCheck::kOk) {
      throw SessionRefused(
          h == HeaderCheck::kOtherChannel ? ErrorCode::kWrongChannel : ErrorCode::kProtocolMismatch,
          replyHeaderProblem(Channel::kSession, h, endpoint_));
    }
    v3::SessionReply reply;
    if (!reply.ParseFromArray(msg.data(), static_cast<int>(msg.size()))) {
      throw SessionRefused(ErrorCode::kMalformed, "the server's reply did not parse");
    }
    if (reply.request_id() != id) continue;  // a late reply to an earlier, timed-out request
    if (reply.has_error()) {
      throw SessionRefused(static_cast<ErrorCode>(reply.error().code()), reply.error().message());
    }
    return reply;
  }
}

DaemonStatus SessionClient::status() {
  v3::SessionRequest r;
  r.mutable_status();
  return fromProto(call(r).status());
}

std::vector<double> SessionClient::reset(const std::vector<double>& q) {
  v3::SessionRequest r;
  auto* reset = r.mutable_reset();
  for (double v : q) reset->add_joint_position_rad(v);
  const auto rep = call(r).reset();
  return {rep.joint_position_rad().begin(), rep.joint_position_rad().end()};
}

double SessionClient::setPayload(double mass_kg) {
  v3::SessionRequest r;
  r.mutable_set_payload()->set_mass_kg(mass_kg);
  return call(r).payload().mass_kg();
}

ScenarioInfo SessionClient::loadScenario(const std::string& emulator_config_path) {
  v3::SessionRequest r;
  r.mutable_load_scenario()->set_emulator_config_path(emulator_config_path);
  const v3::ScenarioReply s = call(r).scenario();
  return {s.emulator_config_path(), s.robot_name(), s.joint_count()};
}

Eigen::Vector3d SessionClient::setProbe(const v3::SetProbeRequest& probe) {
  v3::SessionRequest r;
  *r.mutable_set_probe() = probe;
  const auto t = call(r).probe().target_m();
  return {t.x(), t.y(), t.z()};
}

int64_t SessionClient::setWrench(const v3::WrenchProfile& profile) {
  v3::SessionRequest r;
  *r.mutable_set_wrench()->mutable_profile() = profile;
  return call(r).wrench().profile().start_time_ns();
}

TruthPage SessionClient::groundTruth(bool history, uint64_t from_step, uint32_t max_samples) {
  v3::SessionRequest r;
  auto* g = r.mutable_ground_truth();
  g->set_history(history);
  g->set_from_step(from_step);
  g->set_max_samples(max_samples);
  return fromProto(call(r).ground_truth());
}

EventPage SessionClient::events(uint64_t after_sequence) {
  v3::SessionRequest r;
  r.mutable_events()->set_after_sequence(after_sequence);
  return fromProto(call(r).events());
}

}  // namespace hil::session
