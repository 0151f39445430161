#include "hil/wire/drive_codec.h"

#include <google/protobuf/arena.h>

#include <array>
#include <vector>

#include "hil/v3/drive.pb.h"
#include "hil/wire/drive_convert.h"

namespace hil {
namespace {

// Each decode or encode resets its arena and builds the message in the arena's first
// block, which we own: protobuf then never asks the heap for memory in the cycle.
constexpr size_t kArenaBytes = 64 * 1024;

class ArenaSlot {
 public:
  ArenaSlot() : block_(kArenaBytes), arena_(options()) {}
  google::protobuf::Arena& fresh() {
    arena_.Reset();
    return arena_;
  }

 private:
  google::protobuf::ArenaOptions options() {
    google::protobuf::ArenaOptions o;
    o.initial_block = block_.data();
    o.initial_block_size = block_.size();
    return o;
  }
  std::vector<char> block_;
  google::protobuf::Arena arena_;
};

v3::TimingMode toWire(TimingMode m) {
  return m == TimingMode::kRealtime ? v3::TIMING_MODE_REALTIME : v3::TIMING_MODE_LOCKSTEP;
}

}  // namespace

struct DriveCodec::Impl {
  ArenaSlot decode_arena;
  ArenaSlot encode_arena;
  std::array<uint8_t, kMaxFrameBytes> out{};
  std::string scratch;  // only for the setup-time messages (handshake, error)

  template <typename Msg>
  std::span<const uint8_t> serialize(const Msg& msg) {
    const size_t n = msg.ByteSizeLong();
    if (n > out.size()) return {};
    msg.SerializeWithCachedSizesToArray(out.data());
    return {out.data(), n};
  }
};

DriveCodec::DriveCodec() : impl_(std::make_unique<Impl>()) {}
DriveCodec::~DriveCodec() = default;

ControllerMessageKind DriveCodec::decodeControllerMessage(const void* data, size_t size,
                                                          DriveCommandFrame& command,
                                                          HelloInfo& hello, WireError& error) {
  auto* msg =
      google::protobuf::Arena::CreateMessage<v3::ControllerMessage>(&impl_->decode_arena.fresh());
  if (size > kMaxFrameBytes) {
    error = {ErrorCode::kResourceExhausted, "a drive message of " + std::to_string(size) +
                                                " bytes; the drive channel takes at most " +
                                                std::to_string(kMaxFrameBytes)};
    return ControllerMessageKind::kInvalid;
  }
  if (!msg->ParseFromArray(data, static_cast<int>(size))) {
    error = {ErrorCode::kMalformed, "drive message is not a hil.v3.ControllerMessage"};
    return ControllerMessageKind::kInvalid;
  }
  switch (msg->msg_case()) {
    case v3::ControllerMessage::kHello:
      hello.protocol_version = msg->hello().protocol_version();
      hello.client_name = msg->hello().client_name().substr(0, 64);
      return ControllerMessageKind::kHello;
    case v3::ControllerMessage::kCommand: {
      if (!fromProto(msg->command(), command, error)) return ControllerMessageKind::kInvalid;
      return ControllerMessageKind::kCommand;
    }
    case v3::ControllerMessage::kGoodbye:
      return ControllerMessageKind::kGoodbye;
    case v3::ControllerMessage::MSG_NOT_SET:
      break;
  }
  error = {ErrorCode::kUnknownMessage, "drive message carries no hello, command or goodbye"};
  return ControllerMessageKind::kInvalid;
}

std::span<const uint8_t> DriveCodec::encodeFeedback(const DriveFeedbackFrame& f) {
  auto* msg =
      google::protobuf::Arena::CreateMessage<v3::EmulatorMessage>(&impl_->encode_arena.fresh());
  toProto(f, msg->mutable_feedback());
  return impl_->serialize(*msg);
}

std::span<const uint8_t> DriveCodec::encodeHandshake(const HandshakeInfo& h) {
  v3::EmulatorMessage msg;
  auto* hs = msg.mutable_handshake();
  hs->set_protocol_version(h.protocol_version);
  hs->set_robot_name(h.robot_name);
  hs->set_joint_count(static_cast<uint32_t>(h.joints.size()));
  for (const auto& j : h.joints) {
    auto* w = hs->add_joints();
    w->set_name(j.name);
    w->set_encoder_counts_per_rev(j.encoder_counts_per_rev);
    w->set_gear_ratio(j.gear_ratio);
    w->set_rated_torque_nm(j.rated_torque_nm);
    w->set_voltage_limit_v(j.voltage_limit_v);
    w->set_max_torque_permille(j.max_torque_permille);
  }
  hs->set_command_interface(h.command_interface == CommandInterface::kDigitalTorque
                                ? v3::COMMAND_INTERFACE_DIGITAL_TORQUE
                                : v3::COMMAND_INTERFACE_ANALOG_VOLTAGE);
  hs->set_control_period_ns(h.control_period_ns);
  hs->set_timing_mode(toWire(h.timing_mode));
  hs->set_watchdog_periods(h.watchdog_periods);
  hs->set_fault_word(h.fault_word);
  for (const SensorInfo& s : h.sensors) toProto(s, hs->add_sensors());
  hs->set_server_kind(h.server_kind == ServerKind::kBridge     ? v3::SERVER_KIND_BRIDGE
                      : h.server_kind == ServerKind::kEmulator ? v3::SERVER_KIND_EMULATOR
                                                               : v3::SERVER_KIND_UNSPECIFIED);
  hs->set_drive_interface(h.drive_interface);
  return impl_->serialize(msg);
}

std::span<const uint8_t> DriveCodec::encodeError(const WireError& e) {
  v3::EmulatorMessage msg;
  msg.mutable_error()->set_code(static_cast<v3::ErrorCode>(e.code));
  msg.mutable_error()->set_message(e.message.substr(0, 1024));
  return impl_->serialize(msg);
}

std::span<const uint8_t> DriveCodec::encodeHello(const HelloInfo& h) {
  v3::ControllerMessage msg;
  msg.mutable_hello()->set_protocol_version(h.protocol_version);
  msg.mutable_hello()->set_client_name(h.client_name);
  return impl_->serialize(msg);
}

std::span<const uint8_t> DriveCodec::encodeCommand(const DriveCommandFrame& c) {
  auto* msg =
      google::protobuf::Arena::CreateMessage<v3::ControllerMessage>(&impl_->encode_arena.fresh());
  toProto(c, msg->mutable_command());
  return impl_->serialize(*msg);
}

std::span<const uint8_t> DriveCodec::encodeGoodbye() {
  v3::ControllerMessage msg;
  msg.mutable_goodbye();
  return impl_->serialize(msg);
}

EmulatorMessageKind DriveCodec::decodeEmulatorMessage(const void* data, size_t size,
                                                      DriveFeedbackFrame& f,
                                                      HandshakeInfo& handshake, WireError& error) {
  auto* msg =
      google::protobuf::Arena::CreateMessage<v3::EmulatorMessage>(&impl_->decode_arena.fresh());
  if (size > kMaxFrameBytes || !msg->ParseFromArray(data, static_cast<int>(size))) {
    error = {ErrorCode::kMalformed, "drive message is not a hil.v3.EmulatorMessage"};
    return EmulatorMessageKind::kInvalid;
  }
  switch (msg->msg_case()) {
    case v3::EmulatorMessage::kFeedback: {
      if (!fromProto(msg->feedback(), f, error)) return EmulatorMessageKind::kInvalid;
      return EmulatorMessageKind::kFeedback;
    }
    case v3::EmulatorMessage::kHandshake: {
      const auto& hs = msg->handshake();
      handshake.protocol_version = hs.protocol_version();
      handshake.robot_name = hs.robot_name();
      handshake.joints.clear();
      for (const auto& j : hs.joints()) {
        handshake.joints.push_back({j.name(), j.encoder_counts_per_rev(), j.gear_ratio(),
                                    j.rated_torque_nm(), j.voltage_limit_v(),
                                    j.max_torque_permille()});
      }
      handshake.command_interface = hs.command_interface() == v3::COMMAND_INTERFACE_DIGITAL_TORQUE
                                        ? CommandInterface::kDigitalTorque
                                        : CommandInterface::kAnalogVoltage;
      handshake.control_period_ns = hs.control_period_ns();
      handshake.timing_mode = hs.timing_mode() == v3::TIMING_MODE_REALTIME ? TimingMode::kRealtime
                                                                           : TimingMode::kLockstep;
      handshake.watchdog_periods = hs.watchdog_periods();
      handshake.fault_word = hs.fault_word();
      handshake.sensors.clear();
      for (const auto& w : hs.sensors()) handshake.sensors.push_back(fromProto(w));
      handshake.server_kind = hs.server_kind() == v3::SERVER_KIND_BRIDGE ? ServerKind::kBridge
                              : hs.server_kind() == v3::SERVER_KIND_EMULATOR
                                  ? ServerKind::kEmulator
                                  : ServerKind::kUnspecified;
      handshake.drive_interface = hs.drive_interface();
      return EmulatorMessageKind::kHandshake;
    }
    case v3::EmulatorMessage::kError:
      error = {static_cast<ErrorCode>(msg->error().code()), msg->error().message()};
      return EmulatorMessageKind::kError;
    case v3::EmulatorMessage::MSG_NOT_SET:
      break;
  }
  error = {ErrorCode::kUnknownMessage, "drive message carries no known payload"};
  return EmulatorMessageKind::kInvalid;
}

}  // namespace hil
