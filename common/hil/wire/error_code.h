#pragma once
#include <cstddef>
#include <string>

namespace hil {

// Mirrors hil.v3.ErrorCode; the numeric values are the wire values.
enum class ErrorCode : int {
  kUnspecified = 0,
  kMalformed = 1,
  kUnknownMessage = 2,
  kProtocolMismatch = 3,
  kNotConnected = 4,
  kLeaseHeld = 5,
  kWrongJointCount = 6,
  kNotFinite = 7,
  kOutOfRange = 8,
  kStaleSequence = 9,
  kInvalidArgument = 10,
  kInternal = 11,
  kHistoryLost = 12,
  kUnimplemented = 13,
  kWrongChannel = 14,
  kResourceExhausted = 15,
};
inline constexpr size_t kErrorCodeCount = 16;

const char* toString(ErrorCode code);

struct WireError {
  ErrorCode code = ErrorCode::kUnspecified;
  std::string message;
};

}  // namespace hil
