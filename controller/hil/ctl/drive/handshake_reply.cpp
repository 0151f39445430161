#include "hil/ctl/drive/handshake_reply.h"

#include <stdexcept>
#include <string>

namespace hil::ctl {

const HandshakeInfo& readHandshakeReply(DriveCodec& codec, const uint8_t* bytes, size_t size,
                                        HandshakeInfo& handshake, DriveFeedbackFrame& feedback) {
  WireError error;
  switch (codec.decodeEmulatorMessage(bytes, size, feedback, handshake, error)) {
    case EmulatorMessageKind::kHandshake:
      if (handshake.protocol_version != kProtocolVersion) {
        throw std::runtime_error("drive endpoint speaks drive protocol " +
                                 std::to_string(handshake.protocol_version) + ", this controller " +
                                 std::to_string(kProtocolVersion));
      }
      return handshake;
    case EmulatorMessageKind::kError:
      throw HelloRefused(error.code, std::string("drive endpoint refused the handshake (") +
                                         toString(error.code) + "): " + error.message);
    default:
      throw std::runtime_error("drive endpoint answered the hello with something else");
  }
}

}  // namespace hil::ctl
