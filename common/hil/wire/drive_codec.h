#pragma once
// Convert layer between the drive-channel protobuf messages and the plain frames.
// Encoding and decoding reuse preallocated arenas and buffers: after construction the
// cyclic calls (command, feedback) do not touch the heap.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil {

enum class ControllerMessageKind { kHello, kCommand, kGoodbye, kInvalid };
enum class EmulatorMessageKind { kHandshake, kFeedback, kError, kInvalid };

class DriveCodec {
 public:
  DriveCodec();
  ~DriveCodec();
  DriveCodec(const DriveCodec&) = delete;
  DriveCodec& operator=(const DriveCodec&) = delete;

  // Largest encoded frame the codec produces; receive buffers use this too.
  static constexpr size_t kMaxFrameBytes = 4096;

  // --- emulator side ---
  // On kInvalid, `error` says why (malformed bytes, unknown message, too many joints).
  ControllerMessageKind decodeControllerMessage(const void* data, size_t size,
                                                DriveCommandFrame& command, HelloInfo& hello,
                                                WireError& error);
  // Returns the encoded bytes (a view into the codec's buffer, valid until the next call).
  std::span<const uint8_t> encodeFeedback(const DriveFeedbackFrame& feedback);
  std::span<const uint8_t> encodeHandshake(const HandshakeInfo& handshake);
  std::span<const uint8_t> encodeError(const WireError& error);

  // --- controller side ---
  std::span<const uint8_t> encodeHello(const HelloInfo& hello);
  std::span<const uint8_t> encodeCommand(const DriveCommandFrame& command);
  std::span<const uint8_t> encodeGoodbye();
  EmulatorMessageKind decodeEmulatorMessage(const void* data, size_t size,
                                            DriveFeedbackFrame& feedback, HandshakeInfo& handshake,
                                            WireError& error);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil
