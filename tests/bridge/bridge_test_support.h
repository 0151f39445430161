#pragma once
// What the bridge's tests share: the fake configuration, commands, and reading the fake
// back end's write trace (which outputs were written in which period and order).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hil/bridge/config/bridge_config.h"
#include "hil/bridge/io/fake_backend.h"
#include "hil/wire/frames.h"

namespace hil::bridge::test {

inline BridgeConfig fakeConfig(const std::string& name = "fake.yaml") {
  return loadBridgeConfig(std::string(HIL_SOURCE_DIR) + "/configs/bridge/" + name);
}

inline DriveCommandFrame command(uint64_t sequence, int joints, bool enable, double volts = 0.0,
                                 bool fault_reset = false) {
  DriveCommandFrame c;
  c.sequence = sequence;
  c.enable = enable;
  c.fault_reset = fault_reset;
  c.joint_count = joints;
  for (int j = 0; j < joints; ++j) c.voltage[static_cast<size_t>(j)] = volts;
  return c;
}

// Where in `trace` the safe state starts at or after `from`: every joint's output to
// 0 V, then every enable off, then every brake on, nothing between. -1 if it is not
// there complete.
inline long safeStateAt(const std::vector<FakeWrite>& trace, size_t from, int joints) {
  const auto n = static_cast<size_t>(joints);
  for (size_t i = from; i + 3 * n <= trace.size(); ++i) {
    bool ok = true;
    for (size_t k = 0; k < 3 * n && ok; ++k) {
      const FakeWrite& w = trace[i + k];
      const auto kind = k < n       ? FakeWrite::Kind::kVoltage
                        : k < 2 * n ? FakeWrite::Kind::kEnable
                                    : FakeWrite::Kind::kBrake;
      const double value = k < n ? 0.0 : k < 2 * n ? 0.0 : 1.0;
      ok = w.kind == kind && w.joint == static_cast<int>(k % n) && w.value == value &&
           w.period == trace[i].period;
    }
    if (ok) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace hil::bridge::test
