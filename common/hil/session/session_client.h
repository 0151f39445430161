#pragma once
// Request/reply client for the daemon's session channel. A DEALER with a receive
// timeout: a dead daemon gives a SessionTimeout, never a hang; after a timeout the
// socket is rebuilt so that a late reply cannot be taken for the next request's.
#include <chrono>
#include <stdexcept>
#include <string>
#include <zmq.hpp>

#include "hil/net/handshake_watch.h"
#include "hil/net/socket_factory.h"
#include "hil/session/session_types.h"
#include "hil/v3/session.pb.h"
#include "hil/wire/error_code.h"

namespace hil::session {

class SessionTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The daemon answered with a typed error.
class SessionRefused : public std::runtime_error {
 public:
  SessionRefused(ErrorCode code, const std::string& message)
      : std::runtime_error(message), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

class SessionClient {
 public:
  SessionClient(zmq::context_t& ctx, std::string endpoint,
                std::chrono::milliseconds timeout = std::chrono::milliseconds(3000),
                net::Security security = {});

  // Sends the request (request_id is filled in) and returns the reply as it came; throws
  // SessionTimeout or SessionRefused. For requests the typed calls below do not cover.
  v3::SessionReply call(v3::SessionRequest request);

  // The typed calls return plain types (hil/session/session_types.h).
  DaemonStatus status();
  // The joint angles it rests at (the configured home if `joint_position_rad` is empty).
  std::vector<double> reset(const std::vector<double>& joint_position_rad = {});
  // Where the probed link point is (robot base frame, m): the probe's zero.
  Eigen::Vector3d setProbe(const v3::SetProbeRequest& probe);
  double setPayload(double mass_kg);
  // The emulated unit an emulator config on the daemon's machine describes. Refused while
  // a controller holds the drives.
  ScenarioInfo loadScenario(const std::string& emulator_config_path);
  // The emulator time the force starts at.
  int64_t setWrench(const v3::WrenchProfile& profile);
  TruthPage groundTruth(bool history, uint64_t from_step, uint32_t max_samples);
  // The server's event log after `after_sequence` (the last 64 events it holds).
  EventPage events(uint64_t after_sequence);

  const std::string& endpoint() const { return endpoint_; }

 private:
  void connect();
  // Why no reply came: the handshake's failure if there was one, else the usual suspects.
  std::string timeoutText();

  zmq::context_t& ctx_;
  std::string endpoint_;
  std::chrono::milliseconds timeout_;
  net::Security security_;
  zmq::socket_t socket_;
  net::HandshakeWatch handshake_;  // after socket_: closed before it
  uint64_t next_id_ = 1;
};

}  // namespace hil::session
