#include "hil/bridge/config/bridge_config.h"

#include <cmath>

#include "hil/util/yaml_reader.h"

namespace hil::bridge {
namespace {

// A subdevice and channel, and the one more key that the kind of channel has.
ComediChannel readChannel(const YamlReader& r, const std::string& extra_key) {
  r.onlyKeys({"subdevice", "channel", extra_key});
  return {static_cast<int>(r.integer("subdevice", 0, 255)),
          static_cast<int>(r.integer("channel", 0, 1023))};
}

DigitalLine readLine(const YamlReader& parent, const std::string& key) {
  const YamlReader r = parent.child(key);
  DigitalLine line{readChannel(r, "active"), true};
  const std::string active = r.text("active", "high");
  if (active != "high" && active != "low") {
    r.fail("active", "must be 'high' or 'low', not '" + active + "'");
  }
  line.active_high = active == "high";
  return line;
}

void readEncoder(const YamlReader& r, BridgeJoint& j) {
  r.onlyKeys({"subdevice", "channel", "counts_per_rev", "direction", "index", "zero_counts"});
  j.encoder = {static_cast<int>(r.integer("subdevice", 0, 255)),
               static_cast<int>(r.integer("channel", 0, 1023))};
  j.counts_per_rev = static_cast<uint64_t>(r.integer("counts_per_rev", 4, int64_t{1} << 40));
  j.direction = static_cast<int>(r.integer("direction", -1, 1, 1));
  if (j.direction == 0) r.fail("direction", "must be 1 or -1");
  j.index = r.boolean("index", false);
  // A counter of up to 48 bits, read as signed: its reading anywhere in the joint's range.
  constexpr int64_t kCounterRange = int64_t{1} << 47;
  if (r.has("zero_counts")) j.zero_counts = r.integer("zero_counts", -kCounterRange, kCounterRange);
}

BridgeJoint readJoint(const YamlReader& r) {
  r.onlyKeys({"name", "gear_ratio", "rated_torque_nm", "voltage_limit_v", "analog_out", "encoder",
              "enable", "brake_release"});
  BridgeJoint j;
  j.name = r.text("name");
  j.gear_ratio = r.number("gear_ratio", 1e-3, 1e5);
  j.rated_torque_nm = r.number("rated_torque_nm", 1e-6, 1e4);
  j.voltage_limit_v = r.number("voltage_limit_v", 0.1, 10.0, 10.0);
  const YamlReader ao = r.child("analog_out");
  j.analog_out = readChannel(ao, "range_v");
  j.output_range_v = ao.number("range_v", 1.0, 10.0, 10.0);
  if (j.output_range_v < j.voltage_limit_v) {
    ao.fail("range_v", "must cover voltage_limit_v (" + std::to_string(j.voltage_limit_v) + " V)");
  }
  readEncoder(r.child("encoder"), j);
  j.enable = readLine(r, "enable");
  j.brake_release = readLine(r, "brake_release");
  return j;
}

void readBackend(const YamlReader& root, BridgeConfig& c) {
  const std::string backend = root.text("backend");
  if (backend == "fake") {
    c.backend = BackendKind::kFake;
  } else if (backend != "comedi") {
    root.fail("backend", "must be 'comedi' or 'fake', not '" + backend + "'");
  }
  if (root.has("comedi")) {
    const YamlReader cm = root.child("comedi");
    cm.onlyKeys({"device", "calibration"});
    c.device = cm.text("device", c.device);
    c.use_calibration = cm.boolean("calibration", true);
  }
  const std::string timing = root.text("timing", "realtime");
  if (timing == "lockstep") {
    c.timing_mode = TimingMode::kLockstep;
    if (c.backend != BackendKind::kFake) {
      root.fail("timing", "lockstep needs the fake back end: hardware runs on its own clock");
    }
  } else if (timing != "realtime") {
    root.fail("timing", "must be 'realtime' or 'lockstep', not '" + timing + "'");
  }
}

std::string readEndpoint(const YamlReader& root, const std::string& key,
                         const std::string& fallback) {
  const std::string e = root.text(key, fallback);
  for (const char* scheme : {"ipc://", "tcp://", "ws://", "inproc://"}) {
    if (e.rfind(scheme, 0) == 0 && e.size() > std::string(scheme).size()) return e;
  }
  root.fail(key, "must be a ZeroMQ endpoint (ipc://PATH, tcp://ADDRESS:PORT), not '" + e + "'");
}

// One list per quantity, a value per joint; without the block 1 kg m^2, 1 N m s/rad, 0 rad.
FakePlant readFake(const YamlReader& root, size_t n) {
  FakePlant f{std::vector<double>(n, 1.0), std::vector<double>(n, 1.0),
              std::vector<double>(n, 0.0)};
  if (!root.has("fake")) return f;
  const YamlReader r = root.child("fake");
  r.onlyKeys({"inertia_kgm2", "damping_nms_per_rad", "start_rad"});
  f.inertia_kgm2 = r.numbers("inertia_kgm2", n, 1e-6, 1e3);
  f.damping_nms_per_rad = r.numbers("damping_nms_per_rad", n, 0.0, 1e3);
  if (r.has("start_rad")) f.start_rad = r.numbers("start_rad", n, -100.0, 100.0);
  return f;
}

}  // namespace

BridgeConfig loadBridgeConfig(const std::string& path) {
  const YamlReader root = YamlReader::load(path);
  root.onlyKeys({"robot_name", "backend", "comedi", "timing", "control_period_ms",
                 "watchdog_periods", "session_endpoint", "estop", "joints", "fake"});
  BridgeConfig c;
  c.file = path;
  c.robot_name = root.text("robot_name");
  readBackend(root, c);
  c.control_period_ns = std::llround(root.number("control_period_ms", 0.1, 100.0, 1.0) * 1e6);
  c.watchdog_periods = static_cast<uint32_t>(root.integer("watchdog_periods", 1, 10000, 20));
  c.session_endpoint = readEndpoint(root, "session_endpoint", c.session_endpoint);
  c.estop = readLine(root, "estop");
  for (const YamlReader& j : root.list("joints")) c.joints.push_back(readJoint(j));
  if (c.joints.empty() || c.joints.size() > static_cast<size_t>(kMaxJoints)) {
    root.fail("joints", "needs 1 to " + std::to_string(kMaxJoints) + " joints");
  }
  c.fake = readFake(root, c.joints.size());
  return c;
}

}  // namespace hil::bridge
