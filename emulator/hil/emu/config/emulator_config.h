#pragma once
// The emulator's YAML configuration as plain structs, validated on load with messages
// that name the file and the key. These are the *nominal* values; as_built.h adds the
// seeded deviations of the emulated unit.
#include <cstdint>
#include <string>
#include <vector>

#include "hil/drive/drive_watchdog.h"
#include "hil/emu/drives/drive.h"
#include "hil/emu/faults/fault_injector.h"
#include "hil/emu/plant/plant_model.h"
#include "hil/emu/plant/plant_state.h"
#include "hil/emu/sensors/encoder.h"
#include "hil/emu/sensors/sensor.h"
#include "hil/faults/fault_catalogue.h"
#include "hil/wire/frames.h"

namespace hil::emu {

using drive::WatchdogReaction;  // the shared drive server's (hil/drive)

struct AsBuiltSpread {
  uint64_t seed = 1;
  double mass_rel = 0.0;  // 1-sigma relative deviation of link masses
  double com_m = 0.0;     // 1-sigma deviation of each COM coordinate
  double inertia_rel = 0.0;
  double stiffness_rel = 0.0;
  double friction_rel = 0.0;
  double encoder_offset_rad = 0.0;  // at the motor shaft
  double drive_gain_rel = 0.0;
  double drive_offset_v = 0.0;
  // The geometry as machined and assembled (1 sigma): each joint origin's position, the
  // joint's zero about its axis, the tilt of its axis.
  double joint_origin_m = 0.0;
  double joint_offset_rad = 0.0;
  double axis_tilt_rad = 0.0;
};

struct EmulatorConfig {
  std::string file;
  PlantModel plant;  // nominal
  std::vector<DriveParams> drives;
  CommandInterface command_interface = CommandInterface::kAnalogVoltage;  // every drive's
  std::vector<EncoderParams> encoders;
  std::vector<SensorBuilder> sensors;  // besides the encoders, in the handshake's order
  AsBuiltSpread as_built;
  TimingMode timing_mode = TimingMode::kLockstep;
  uint32_t watchdog_periods = 20;
  WatchdogReaction watchdog_reaction = WatchdogReaction::kTorqueOff;
  double quick_stop_s = 0.2;
  ChannelLatency latency;
  FaultScheduleText faults;  // armed at start and at every reset
  double command_range_v = 12.0;
  size_t history_samples = 65536;
};

EmulatorConfig loadEmulatorConfig(const std::string& path);

}  // namespace hil::emu
