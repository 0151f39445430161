#include "hil/bridge/io/fake_backend.h"

#include <cmath>
#include <numbers>

namespace hil::bridge {

FakeBackend::FakeBackend(const BridgeConfig& config)
    : period_s_(static_cast<double>(config.control_period_ns) * 1e-9) {
  for (size_t k = 0; k < config.joints.size(); ++k) {
    const BridgeJoint& j = config.joints[k];
    Joint f;
    const double n2 = j.gear_ratio * j.gear_ratio;
    f.inertia_kgm2 = config.fake.inertia_kgm2[k] / n2;  // at the motor shaft
    f.damping = config.fake.damping_nms_per_rad[k] / n2;
    f.phi = config.fake.start_rad[k] * j.gear_ratio;
    f.torque_per_v = j.rated_torque_nm / j.voltage_limit_v;
    f.gear_ratio = j.gear_ratio;
    f.counts_per_rad = static_cast<double>(j.counts_per_rev) / (2.0 * std::numbers::pi);
    joints_.push_back(f);
  }
  trace_.resize(kTraceCapacity);
}

bool FakeBackend::readInputs(IoInputs& in) {
  // Ten semi-implicit Euler substeps per period: the damping's time constant is far
  // longer than a period, the substeps only smooth the brake's stop.
  constexpr int kSubsteps = 10;
  const double h = period_s_ / kSubsteps;
  for (size_t k = 0; k < joints_.size(); ++k) {
    Joint& j = joints_[k];
    const double torque = j.enabled ? j.torque_per_v * j.volts : 0.0;
    for (int s = 0; s < kSubsteps; ++s) {
      j.phid = j.braked ? 0.0 : j.phid + h * (torque - j.damping * j.phid) / j.inertia_kgm2;
      j.phi += h * j.phid;
    }
    in.counts[k] = std::llround(j.phi * j.counts_per_rad);
    in.counter[k] = in.counts[k];  // the plant's counters read the joint's counts
  }
  in.estop_pressed = estop_.load(std::memory_order_relaxed);
  period_.fetch_add(1, std::memory_order_relaxed);
  return true;
}

void FakeBackend::record(FakeWrite::Kind kind, int joint, double value) {
  trace_[writes_++ % kTraceCapacity] = {period(), kind, joint, value};
}

std::vector<FakeWrite> FakeBackend::trace() const {
  std::vector<FakeWrite> out;
  const uint64_t first = writes_ > kTraceCapacity ? writes_ - kTraceCapacity : 0;
  for (uint64_t w = first; w < writes_; ++w) out.push_back(trace_[w % kTraceCapacity]);
  return out;
}

bool FakeBackend::writeVoltage(int joint, double volts) {
  joints_[static_cast<size_t>(joint)].volts = volts;
  record(FakeWrite::Kind::kVoltage, joint, volts);
  return true;
}

bool FakeBackend::writeEnable(int joint, bool on) {
  joints_[static_cast<size_t>(joint)].enabled = on;
  record(FakeWrite::Kind::kEnable, joint, on ? 1.0 : 0.0);
  return true;
}

bool FakeBackend::writeBrake(int joint, bool engaged) {
  joints_[static_cast<size_t>(joint)].braked = engaged;
  record(FakeWrite::Kind::kBrake, joint, engaged ? 1.0 : 0.0);
  return true;
}

double FakeBackend::jointAngle(int joint) const {
  const Joint& j = joints_[static_cast<size_t>(joint)];
  return j.phi / j.gear_ratio;
}

double FakeBackend::jointVelocity(int joint) const {
  const Joint& j = joints_[static_cast<size_t>(joint)];
  return j.phid / j.gear_ratio;
}

}  // namespace hil::bridge
