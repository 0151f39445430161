#pragma once
// The emulator core behind the SDK's DriveLink, in one process, through both
// sides' codecs: the whole cycle of controller and emulator, lockstep, without sockets.
#include <chrono>
#include <stdexcept>
#include <string>

#include "hil/emu/server/emulator_core.h"
#include "hil/sdk/drive_link.h"
#include "hil/wire/drive_codec.h"

namespace hil::test {

class CoreDriveLink : public sdk::DriveLink {
 public:
  explicit CoreDriveLink(emu::EmulatorCore& core) : core_(core) {}
  HandshakeInfo connect(const std::string&, std::chrono::milliseconds) override {
    core_.beginSession();
    pending_ = true;  // the first feedback follows the handshake
    return core_.handshake();
  }
  sdk::ReceiveStatus receive(DriveFeedbackFrame& fb, WireError& error,
                             std::chrono::milliseconds) override {
    if (!pending_) return sdk::ReceiveStatus::kTimeout;
    pending_ = false;
    if (rejected_) {
      error = error_;
      rejected_ = false;
      return sdk::ReceiveStatus::kError;
    }
    const auto bytes = emulator_.encodeFeedback(core_.feedback());
    return controller_.decodeEmulatorMessage(bytes.data(), bytes.size(), fb, scratch_, error) ==
                   EmulatorMessageKind::kFeedback
               ? sdk::ReceiveStatus::kFeedback
               : sdk::ReceiveStatus::kError;
  }
  bool send(const DriveCommandFrame& c) override {
    const auto bytes = controller_.encodeCommand(c);
    if (emulator_.decodeControllerMessage(bytes.data(), bytes.size(), decoded_, hello_, error_) !=
        ControllerMessageKind::kCommand) {
      throw std::logic_error("the command did not survive its codec");
    }
    pending_ = true;
    if (!core_.validate(decoded_, error_)) {
      rejected_ = true;
      return true;
    }
    core_.accept(decoded_);
    core_.advance();
    ++periods_;
    return true;
  }
  void goodbye() override { core_.beginSession(); }
  uint64_t periods() const { return periods_; }

 private:
  emu::EmulatorCore& core_;
  DriveCodec emulator_, controller_;
  DriveCommandFrame decoded_;
  HelloInfo hello_;
  HandshakeInfo scratch_;
  WireError error_;
  bool pending_ = false, rejected_ = false;
  uint64_t periods_ = 0;
};

}  // namespace hil::test
