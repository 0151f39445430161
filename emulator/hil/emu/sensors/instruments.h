#pragma once
// What the drive interface measures and reports each period: the motor encoders, the
// scenario's sensors in their order, the sensor faults (SensorFaultStage) and the sensor
// latency (FeedbackDelayLine), into the feedback frame. Nothing allocates once built.
#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hil/emu/faults/fault_injector.h"
#include "hil/emu/faults/sensor_fault_stage.h"
#include "hil/emu/sensors/encoder.h"
#include "hil/emu/sensors/feedback_delay_line.h"
#include "hil/emu/sensors/mounted_sensor.h"
#include "hil/emu/sensors/sensor.h"
#include "hil/util/state_archive.h"
#include "hil/wire/error_code.h"
#include "hil/wire/frames.h"

namespace hil::emu {

// What the drives report with the measurement: the command the feedback answers, each
// joint's status word, the latched fault word.
struct DriveReport {
  uint64_t sequence = 0;
  const std::array<uint32_t, kMaxJoints>& status;
  uint32_t fault_word = 0;
};

class Instruments {
 public:
  // The encoders as built, the scenario's sensors in their order. Throws ConfigError
  // (naming `config_file`) for more samples than a frame holds or two of one name.
  Instruments(const std::vector<EncoderParams>& encoders, const std::vector<SensorBuilder>& sensors,
              const std::string& config_file);

  const std::vector<SensorInfo>& sensorInfos() const { return infos_; }
  int trackers() const { return sensor_faults_->trackers(); }
  int accelerometers() const { return sensor_faults_->accelerometers(); }

  // The period just stepped (`context`), as the controller gets it after the sensor
  // faults and the latency; `faults` draws the faults' noise.
  const DriveFeedbackFrame& measure(const SensorContext& context, const DriveReport& drives,
                                    FaultInjector& faults);
  const DriveFeedbackFrame& feedback() const { return *delivered_; }

  // Mounts the scenario's probe with its zero where the link point is at `state`; that
  // point into `target`. False (and why) without a probe or for a setting it refuses.
  bool mountProbe(ProbeSetting s, const ArmPlant& plant, const PlantState& state,
                  Eigen::Vector3d& target, WireError& error);
  void unmountProbe();

  // A new controller session: the latency builds up again, nothing of the last is sent.
  void beginSession();
  // A reset testbed: noise streams restart, queues empty, sensor faults cleared.
  void reset();

  // The snapshot's three parts, in the order the snapshot format lists them.
  void visitFeedback(StateArchive& a) { a(feedback_); }
  void visitState(StateArchive& a);
  void visitDelivered(StateArchive& a);

 private:
  void buildSensors(const std::vector<SensorBuilder>& sensors, const std::string& config_file);

  std::vector<Encoder> encoders_;
  std::vector<std::unique_ptr<Sensor>> sensors_;
  std::vector<SensorInfo> infos_;
  MountedSensor* probe_ = nullptr;  // the scenario's probe, if it has one
  int probe_sample_ = -1;
  std::unique_ptr<SensorFaultStage> sensor_faults_;
  FeedbackDelayLine delay_line_;
  DriveFeedbackFrame feedback_;  // the period just measured, before latency
  const DriveFeedbackFrame* delivered_ = &feedback_;
};

}  // namespace hil::emu
