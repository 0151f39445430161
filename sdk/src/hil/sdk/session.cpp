#include "hil_arm/session.h"

#include "hil/faults/fault_schedule_file.h"
#include "hil/net/curve_keys.h"
#include "hil/session/fault_convert.h"
#include "hil/session/session_client.h"
#include "hil/session/session_convert.h"

namespace hil_arm {

struct Session::Impl {
  Impl(const std::string& endpoint, std::chrono::milliseconds timeout, hil::net::Security security)
      : client(ctx, endpoint, timeout, std::move(security)) {}
  zmq::context_t ctx{1};
  hil::session::SessionClient client;

  // The client's exceptions as the SDK's.
  template <typename F>
  auto typed(F call) -> decltype(call()) {
    try {
      return call();
    } catch (const hil::session::SessionRefused& e) {
      if (e.code() == hil::ErrorCode::kWrongChannel) throw WrongChannel(e.what());
      if (e.code() == hil::ErrorCode::kProtocolMismatch) throw IncompatibleVersion(e.what());
      throw CommandRefused(e.what(), static_cast<int>(e.code()), hil::toString(e.code()));
    } catch (const hil::session::SessionTimeout& e) {
      throw NetworkException(e.what());
    }
  }
  hil::v3::SessionReply call(hil::v3::SessionRequest r) {
    return typed([&] { return client.call(std::move(r)); });
  }
  int64_t wrench(const hil::v3::WrenchProfile& p) {
    return typed([&] { return client.setWrench(p); });
  }
};

Session::Session(const std::string& endpoint, std::chrono::milliseconds timeout,
                 const std::string& curve_key_file, const std::string& server_key_file)
    : impl_(std::make_unique<Impl>(endpoint, timeout,
                                   hil::net::curveClient(curve_key_file, server_key_file))) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

Status Session::status() {
  return impl_->typed([&] { return impl_->client.status(); });
}

std::vector<double> Session::reset(const std::vector<double>& q) {
  return impl_->typed([&] { return impl_->client.reset(q); });
}

double Session::setPayload(double mass_kg) {
  return impl_->typed([&] { return impl_->client.setPayload(mass_kg); });
}

namespace {
hil::v3::WrenchProfile profile(hil::v3::WrenchProfile::Shape shape, const Eigen::Vector3d& f,
                               double duration_s) {
  hil::v3::WrenchProfile p;
  p.set_shape(shape);
  p.mutable_force_n()->set_x(f.x());
  p.mutable_force_n()->set_y(f.y());
  p.mutable_force_n()->set_z(f.z());
  p.set_duration_s(duration_s);
  return p;
}
}  // namespace

int64_t Session::setForce(const Eigen::Vector3d& force_n, double duration_s) {
  return impl_->wrench(profile(hil::v3::WrenchProfile::SHAPE_CONSTANT, force_n, duration_s));
}

int64_t Session::setSinusoidalForce(const Eigen::Vector3d& force_n, double frequency_hz,
                                    double duration_s) {
  hil::v3::WrenchProfile p = profile(hil::v3::WrenchProfile::SHAPE_SINUSOID, force_n, duration_s);
  p.set_frequency_hz(frequency_hz);
  return impl_->wrench(p);
}

void Session::clearForce() {
  (void)impl_->wrench(profile(hil::v3::WrenchProfile::SHAPE_NONE, Eigen::Vector3d::Zero(), 0.0));
}

uint32_t Session::setFaults(const std::string& schedule_yaml) {
  const hil::FaultScheduleText text = hil::loadFaultSchedule(schedule_yaml);
  hil::v3::SessionRequest r;
  hil::toProto(text, r.mutable_set_fault_schedule());
  return impl_->call(r).fault_schedule().scheduled();
}

void Session::clearFaults() {
  hil::v3::SessionRequest r;
  r.mutable_set_fault_schedule();
  (void)impl_->call(r);
}

RecordingState Session::startRecording(const std::string& path) {
  hil::v3::SessionRequest r;
  r.mutable_start_recording()->set_path(path);
  return hil::fromProto(impl_->call(r).recording());
}

RecordingState Session::stopRecording() {
  hil::v3::SessionRequest r;
  r.mutable_stop_recording();
  return hil::fromProto(impl_->call(r).recording());
}

EventPage Session::events(uint64_t after_sequence) {
  return impl_->typed([&] { return impl_->client.events(after_sequence); });
}

}  // namespace hil_arm
