// libFuzzer target: the bytes a peer can send, through decoding and validation.
// The first byte picks the path, the rest is the message:
//   0: drive channel, ControllerMessage -> frame -> checkCommand (and a re-encoding that
//      must decode to the same frame);
//   1: drive channel the other way, EmulatorMessage -> feedback frame (the controller's
//      side, facing a hardware bridge or a broken emulator);
//   2: session channel, SessionRequest -> fault schedule against the catalogue.
// Any crash, sanitizer report or violated invariant (abort) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "hil/faults/fault_catalogue.h"
#include "hil/session/fault_convert.h"
#include "hil/v3/session.pb.h"
#include "hil/wire/command_check.h"
#include "hil/wire/drive_codec.h"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

void driveCommand(const uint8_t* data, size_t size) {
  static hil::DriveCodec codec;
  hil::DriveCommandFrame c;
  hil::HelloInfo hello;
  hil::WireError e;
  const auto kind = codec.decodeControllerMessage(data, size, c, hello, e);
  if (kind == hil::ControllerMessageKind::kInvalid) {
    require(e.code != hil::ErrorCode::kUnspecified && !e.message.empty());
    return;
  }
  if (kind == hil::ControllerMessageKind::kHello) require(hello.client_name.size() <= 64);
  if (kind != hil::ControllerMessageKind::kCommand) return;
  require(c.joint_count >= 0 && c.joint_count <= hil::kMaxJoints);
  // Against an analog and a digital drive interface of 5 joints.
  for (const auto interface :
       {hil::CommandInterface::kAnalogVoltage, hil::CommandInterface::kDigitalTorque}) {
    if (hil::checkCommand(c, {5, interface, 12.0}, 0, e)) {
      require(c.interface == interface);
      for (int i = 0; i < c.joint_count; ++i) {
        const auto k = static_cast<size_t>(i);
        const double v = c.voltage[k];
        if (interface == hil::CommandInterface::kAnalogVoltage) {
          require(std::isfinite(v) && std::abs(v) <= 12.0);
        } else {
          require(std::abs(c.torque_permille[k]) <= hil::kMaxTorquePermilleWord);
        }
      }
      require(c.sequence > 0);
    } else {
      require(e.code != hil::ErrorCode::kUnspecified && !e.message.empty());
    }
  }
  const auto bytes = codec.encodeCommand(c);
  hil::DriveCommandFrame again;
  require(codec.decodeControllerMessage(bytes.data(), bytes.size(), again, hello, e) ==
          hil::ControllerMessageKind::kCommand);
  require(again.sequence == c.sequence && again.enable == c.enable &&
          again.fault_reset == c.fault_reset && again.joint_count == c.joint_count &&
          (c.joint_count == 0 || again.interface == c.interface) &&
          std::memcmp(again.voltage.data(), c.voltage.data(),
                      sizeof(double) * static_cast<size_t>(c.joint_count)) == 0 &&
          std::memcmp(again.torque_permille.data(), c.torque_permille.data(),
                      sizeof(int32_t) * static_cast<size_t>(c.joint_count)) == 0);
}

void driveFeedback(const uint8_t* data, size_t size) {
  static hil::DriveCodec codec;
  hil::DriveFeedbackFrame f;
  hil::HandshakeInfo h;
  hil::WireError e;
  const auto kind = codec.decodeEmulatorMessage(data, size, f, h, e);
  if (kind == hil::EmulatorMessageKind::kFeedback) {
    require(f.joint_count >= 0 && f.joint_count <= hil::kMaxJoints);
    require(f.sensor_count >= 0 && f.sensor_count <= hil::kMaxSensors);
    for (int i = 0; i < f.sensor_count; ++i) {
      const auto& s = f.sensors[static_cast<size_t>(i)];
      require(s.value_count >= 0 && s.value_count <= hil::kMaxSensorValues);
    }
  }
  if (kind == hil::EmulatorMessageKind::kInvalid) require(e.code != hil::ErrorCode::kUnspecified);
}

void sessionFaults(const uint8_t* data, size_t size) {
  hil::v3::SessionRequest req;
  if (!req.ParseFromArray(data, static_cast<int>(size)) || !req.has_set_fault_schedule()) return;
  hil::FaultSchedule s;
  hil::WireError e;
  if (!hil::makeFaultSchedule(hil::fromProto(req.set_fault_schedule()), s, e)) {
    require(!e.message.empty());
    return;
  }
  for (const auto& f : s.faults) {
    const auto& info = hil::faultInfo(f.kind);
    require(f.duration_ns >= 0 && f.period_ns >= 0 && f.at_time_ns >= 0);
    for (int i = 0; i < info.param_count; ++i) {
      const auto& p = info.params[static_cast<size_t>(i)];
      const double v = f.param[static_cast<size_t>(i)];
      require(std::isfinite(v) && v >= p.lo && v <= p.hi);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  switch (data[0] % 3) {
    case 0:
      driveCommand(data + 1, size - 1);
      break;
    case 1:
      driveFeedback(data + 1, size - 1);
      break;
    default:
      sessionFaults(data + 1, size - 1);
      break;
  }
  return 0;
}
