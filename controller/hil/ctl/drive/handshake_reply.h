#pragma once
// The reply to a Hello as every drive link reads it (ZeroMQ or shm://): the handshake,
// its protocol version checked, or the refusal, thrown with its code and message.
#include <cstddef>
#include <cstdint>

#include "hil/wire/drive_codec.h"
#include "hil/wire/frames.h"

namespace hil::ctl {

//! Decodes `bytes` into `handshake` (`feedback` is scratch); throws std::runtime_error on
//! a refusal, another message or another protocol version.
const HandshakeInfo& readHandshakeReply(DriveCodec& codec, const uint8_t* bytes, size_t size,
                                        HandshakeInfo& handshake, DriveFeedbackFrame& feedback);

}  // namespace hil::ctl
