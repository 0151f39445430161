// Writes hil-fuzz's seed corpus: one valid message of each kind the fuzzer's paths take,
// prefixed with the byte that selects the path.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "hil/faults/fault_catalogue.h"
#include "hil/session/fault_convert.h"
#include "hil/v3/session.pb.h"
#include "hil/wire/drive_codec.h"

namespace {

int written = 0;

void write(const std::string& dir, char path, const void* data, size_t size) {
  std::ofstream out(dir + "/seed-" + std::to_string(++written), std::ios::binary);
  out.put(path);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Path 0: the controller's messages (a hello, commands in volts and in digital torque, a
// NaN, a goodbye).
void writeControllerSeeds(const std::string& dir, hil::DriveCodec& codec) {
  hil::HelloInfo hello;
  hello.client_name = "seed";
  auto b = codec.encodeHello(hello);
  write(dir, 0, b.data(), b.size());
  hil::DriveCommandFrame c;
  c.sequence = 7;
  c.enable = true;
  c.fault_reset = true;
  c.joint_count = 5;
  for (size_t i = 0; i < 5; ++i) c.voltage[i] = 0.5 * static_cast<double>(i) - 1.0;
  b = codec.encodeCommand(c);
  write(dir, 0, b.data(), b.size());
  c.voltage[2] = NAN;
  b = codec.encodeCommand(c);
  write(dir, 0, b.data(), b.size());
  c.interface = hil::CommandInterface::kDigitalTorque;  // a digital drive's torques
  for (size_t i = 0; i < 5; ++i) c.torque_permille[i] = 400 * static_cast<int32_t>(i) - 800;
  b = codec.encodeCommand(c);
  write(dir, 0, b.data(), b.size());
  b = codec.encodeGoodbye();
  write(dir, 0, b.data(), b.size());
}

// Path 1: the emulator's messages (feedback with sensors, a handshake, an error).
void writeEmulatorSeeds(const std::string& dir, hil::DriveCodec& codec) {
  hil::DriveFeedbackFrame f;
  f.sequence = 3;
  f.joint_count = 5;
  f.sensor_count = 2;
  f.sensors[0] = {true, 4'000'000, 7, {0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0}};
  f.sensors[1] = {true, 5'000'000, 1, {-2e-5}};
  f.fault_word = 1;
  auto b = codec.encodeFeedback(f);
  write(dir, 1, b.data(), b.size());
  hil::HandshakeInfo h;
  h.robot_name = "seed";
  h.joints.resize(5);
  h.sensors.push_back({"tracker",
                       "t1",
                       "flange",
                       "station",
                       250.0,
                       0.004,
                       {"x", "y", "z", "qw", "qx", "qy", "qz"},
                       {"m", "m", "m", "1", "1", "1", "1"}});
  b = codec.encodeHandshake(h);
  write(dir, 1, b.data(), b.size());
  b = codec.encodeError({hil::ErrorCode::kOutOfRange, "seed"});
  write(dir, 1, b.data(), b.size());
}

// Path 2: a fault schedule with every kind of the catalogue at its fallback parameters.
void writeFaultScheduleSeed(const std::string& dir) {
  hil::FaultScheduleText s;
  s.seed = 9;
  for (const auto& k : hil::faultCatalogue()) {
    hil::FaultSpecText t;
    t.kind = k.name;
    t.at_time_ns = 1'000'000;
    t.duration_s = 0.01;
    t.period_s = 0.1;
    for (int i = 0; i < k.param_count; ++i) {
      t.parameters[k.params[static_cast<size_t>(i)].name] =
          k.params[static_cast<size_t>(i)].fallback;
    }
    s.faults.push_back(t);
  }
  hil::v3::SessionRequest req;
  hil::toProto(s, req.mutable_set_fault_schedule());
  const std::string bytes = req.SerializeAsString();
  write(dir, 2, bytes.data(), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: hil-fuzz-seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  hil::DriveCodec codec;
  writeControllerSeeds(dir, codec);
  writeEmulatorSeeds(dir, codec);
  writeFaultScheduleSeed(dir);
  std::printf("%d seeds in %s\n", written, dir.c_str());
  return 0;
}
