#pragma once
// The first frame of every drive and session message on ZeroMQ (protocol 3): it names the
// channel and the protocol version, and is checked before a body is decoded, so that a
// message of one channel can never be parsed as one of the other (a drive Goodbye and a
// session reset share their field number). Majordomo's "MDPC01" frame is the model.
// shm:// carries no such frame: its connect packet already says what it is.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hil/wire/error_code.h"

namespace hil {

enum class Channel { kDrive, kSession };

inline constexpr std::string_view kDriveHeader = "hil.drive/3";
inline constexpr std::string_view kSessionHeader = "hil.session/3";

//! The header frame of `channel`, as bytes.
std::span<const uint8_t> channelHeader(Channel channel);

enum class HeaderCheck {
  kOk,
  kMissing,       //!< a message of one frame: a client of protocol 2 or older, or not ours
  kOtherChannel,  //!< the other channel's header (a drive client at the session endpoint)
  kOtherVersion,  //!< this channel at another protocol version
  kUnknown,       //!< anything else
};

//! What the header frame `header` (empty: none came) says, for a server of `expected`.
HeaderCheck checkHeader(Channel expected, std::span<const uint8_t> header);

//! The typed refusal of a message whose header did not check: kWrongChannel or
//! kProtocolMismatch, with a text that says which channel this is. `server` names the
//! program ("hil-emulator"), for the text.
WireError headerRefusal(Channel expected, HeaderCheck check, std::string_view server);

//! Why a reply's header did not check, for a client of `expected` at `endpoint` ("ipc://...
//! is a session endpoint, not a drive endpoint: ...").
std::string replyHeaderProblem(Channel expected, HeaderCheck check, const std::string& endpoint);

}  // namespace hil
