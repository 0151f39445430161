#include "hil/wire/channel_header.h"

#include <algorithm>

namespace hil {
namespace {

std::string_view headerOf(Channel c) {
  return c == Channel::kDrive ? kDriveHeader : kSessionHeader;
}
std::string_view nameOf(Channel c) {
  return c == Channel::kDrive ? "drive" : "session";
}
Channel otherOf(Channel c) {
  return c == Channel::kDrive ? Channel::kSession : Channel::kDrive;
}

// "hil.drive/" of "hil.drive/3": the channel without the version.
bool sameChannel(Channel c, std::string_view header) {
  const std::string_view h = headerOf(c);
  const std::string_view stem = h.substr(0, h.find('/') + 1);
  return header.size() > stem.size() && header.substr(0, stem.size()) == stem;
}

}  // namespace

std::span<const uint8_t> channelHeader(Channel channel) {
  const std::string_view h = headerOf(channel);
  return {reinterpret_cast<const uint8_t*>(h.data()), h.size()};
}

HeaderCheck checkHeader(Channel expected, std::span<const uint8_t> header) {
  if (header.empty()) return HeaderCheck::kMissing;
  const std::string_view h(reinterpret_cast<const char*>(header.data()), header.size());
  if (h == headerOf(expected)) return HeaderCheck::kOk;
  if (sameChannel(otherOf(expected), h)) return HeaderCheck::kOtherChannel;
  if (sameChannel(expected, h)) return HeaderCheck::kOtherVersion;
  return HeaderCheck::kUnknown;
}

WireError headerRefusal(Channel expected, HeaderCheck check, std::string_view server) {
  const std::string here = std::string(server) + "'s " + std::string(nameOf(expected)) +
                           " endpoint (protocol 3: every message begins with a frame \"" +
                           std::string(headerOf(expected)) + "\")";
  switch (check) {
    case HeaderCheck::kOk:
      break;
    case HeaderCheck::kOtherChannel:
      return {ErrorCode::kWrongChannel,
              "this is " + here + ", and the message was for a " +
                  std::string(nameOf(otherOf(expected))) + " endpoint: nothing was done; " +
                  (expected == Channel::kDrive ? "session requests go to the session endpoint"
                                               : "controllers connect to the drive endpoint")};
    case HeaderCheck::kMissing:
      return {ErrorCode::kProtocolMismatch,
              "this is " + here +
                  "; the message had no header frame (a client of protocol 2 "
                  "or older?): nothing was done"};
    case HeaderCheck::kOtherVersion:
    case HeaderCheck::kUnknown:
      return {ErrorCode::kProtocolMismatch,
              "this is " + here + "; the message's header frame is another: nothing was done"};
  }
  return {};
}

std::string replyHeaderProblem(Channel expected, HeaderCheck check, const std::string& endpoint) {
  const std::string want(nameOf(expected));
  switch (check) {
    case HeaderCheck::kOk:
      return {};
    case HeaderCheck::kOtherChannel:
      return endpoint + " is a " + std::string(nameOf(otherOf(expected))) + " endpoint, not a " +
             want + " endpoint: nothing was done (" +
             (expected == Channel::kDrive ? "give the daemon's --drive endpoint"
                                          : "give the daemon's --session endpoint") +
             ")";
    case HeaderCheck::kMissing:
      return endpoint + " answered without a header frame: a server of protocol 2 or older, or " +
             "not a hil-arm " + want + " endpoint";
    case HeaderCheck::kOtherVersion:
      return endpoint + " speaks another version of the " + want +
             " protocol (this client: " + std::string(headerOf(expected)) + ")";
    case HeaderCheck::kUnknown:
      return endpoint + " answered with a header frame that is not hil-arm's: not a hil-arm " +
             want + " endpoint";
  }
  return {};
}

}  // namespace hil
