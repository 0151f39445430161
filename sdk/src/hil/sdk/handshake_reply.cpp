#include "hil/sdk/handshake_reply.h"

#include <string>

namespace hil::sdk {
namespace {

// The holder's name in a LEASE_HELD text: "... leased to controller 'NAME'; ...".
std::string holderIn(const std::string& text) {
  const std::string marker = "leased to controller '";
  const size_t a = text.find(marker);
  if (a == std::string::npos) return {};
  const size_t b = text.find('\'', a + marker.size());
  return b == std::string::npos ? std::string()
                                : text.substr(a + marker.size(), b - a - marker.size());
}

}  // namespace

void throwRefusal(const WireError& e, const std::string& what) {
  const std::string text = what + " (" + toString(e.code) + "): " + e.message;
  switch (e.code) {
    case ErrorCode::kLeaseHeld:
      throw hil_arm::LeaseHeld(text, holderIn(e.message));
    case ErrorCode::kProtocolMismatch:
      throw hil_arm::IncompatibleVersion(text);
    case ErrorCode::kWrongChannel:
      throw hil_arm::WrongChannel(text);
    default:
      throw hil_arm::CommandRefused(text, static_cast<int>(e.code), toString(e.code));
  }
}

const HandshakeInfo& readHandshakeReply(DriveCodec& codec, const uint8_t* bytes, size_t size,
                                        HandshakeInfo& handshake, DriveFeedbackFrame& feedback) {
  WireError error;
  switch (codec.decodeEmulatorMessage(bytes, size, feedback, handshake, error)) {
    case EmulatorMessageKind::kHandshake:
      if (handshake.protocol_version != kProtocolVersion) {
        throw hil_arm::IncompatibleVersion("drive endpoint speaks drive protocol " +
                                           std::to_string(handshake.protocol_version) +
                                           ", this client " + std::to_string(kProtocolVersion));
      }
      return handshake;
    case EmulatorMessageKind::kError:
      throwRefusal(error, "drive endpoint refused the handshake");
    default:
      throw hil_arm::ProtocolException("drive endpoint answered the hello with something else");
  }
}

}  // namespace hil::sdk
