#include "hil/wire/error_code.h"

namespace hil {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kUnspecified:
      return "unspecified";
    case ErrorCode::kMalformed:
      return "malformed";
    case ErrorCode::kUnknownMessage:
      return "unknown-message";
    case ErrorCode::kProtocolMismatch:
      return "protocol-version";
    case ErrorCode::kNotConnected:
      return "not-connected";
    case ErrorCode::kLeaseHeld:
      return "lease-held";
    case ErrorCode::kWrongJointCount:
      return "wrong-joint-count";
    case ErrorCode::kNotFinite:
      return "not-finite";
    case ErrorCode::kOutOfRange:
      return "out-of-range";
    case ErrorCode::kStaleSequence:
      return "stale-sequence";
    case ErrorCode::kInvalidArgument:
      return "invalid-argument";
    case ErrorCode::kInternal:
      return "internal";
    case ErrorCode::kHistoryLost:
      return "history-lost";
    case ErrorCode::kUnimplemented:
      return "unimplemented";
    case ErrorCode::kWrongChannel:
      return "wrong-channel";
    case ErrorCode::kResourceExhausted:
      return "resource-exhausted";
  }
  return "unknown";
}

}  // namespace hil
