#pragma once
// An instrument of the emulated unit besides the motor encoders. The scenario lists its
// sensors (emulator config `sensors:`); the handshake describes each of the samples they
// produce and the feedback carries those samples in the same order. A new kind is one
// file here (the class and its config reader) and one line in sensor_factory.cpp.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "hil/emu/plant/arm_plant.h"
#include "hil/emu/plant/plant_state.h"
#include "hil/util/state_archive.h"
#include "hil/wire/frames.h"

namespace hil::emu {

// What a sensor may look at, once per control period, after the plant stepped.
struct SensorContext {
  int64_t time_ns;
  const PlantState& state;
  const ArmPlant& plant;  // its queries take `state` (pointOnLink, pointMotion)
  const FlangeTruth& flange;
};

// A sensor the session mounts on the arm while the scenario runs (a probe on its stand).
class MountedSensor;

// Which of the catalogue's sample faults act on a sensor's samples: tracker.N and
// accel.N count the samples of the sensors that take them, in the scenario's order.
enum class SampleFaults { kNone, kTracker, kAccelerometer };

class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual SampleFaults sampleFaults() const { return SampleFaults::kNone; }
  // The sensor as the session mounts it, if it is one that is mounted (else null).
  virtual MountedSensor* mounted() { return nullptr; }
  // How many samples it puts into each feedback frame (a tracking system: one per
  // tracker), and what each of them is.
  virtual int samples() const { return 1; }
  virtual void describe(std::vector<SensorInfo>& out) const = 0;
  // Back to its state at a reset (noise streams restart, queues empty).
  virtual void reset() = 0;
  // Its newest samples (those whose latency has passed) into `out` (samples() of them).
  // Called every period; must not allocate.
  virtual void measure(const SensorContext& context, std::span<SensorSample> out) = 0;
  // Everything reset() restarts and measure() changes (noise stream, sample schedule,
  // queue), for a snapshot of the emulator (hil/util/state_archive.h).
  virtual void visitState(StateArchive& a) = 0;
};

// A sensor as the config describes it, built when the scenario is served.
using SensorBuilder = std::function<std::unique_ptr<Sensor>()>;

}  // namespace hil::emu
