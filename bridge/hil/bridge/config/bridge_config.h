#pragma once
// hil-bridge's configuration (configs/bridge/*.yaml): which back end, the loop's period
// and watchdog, and per joint the drive's figures and the board's channels. Read
// strictly: an unknown key, a missing one or a value out of range is a ConfigError that
// names the file and the key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/wire/frames.h"

namespace hil::bridge {

//! A channel of a Comedi subdevice.
struct ComediChannel {
  int subdevice = -1;  //!< -1: not wired
  int channel = 0;
};

//! A digital line and the level that means "active".
struct DigitalLine {
  ComediChannel at;
  bool active_high = true;
};

struct BridgeJoint {
  std::string name;
  double gear_ratio = 1.0;        //!< motor revolutions per joint revolution
  double rated_torque_nm = 0.0;   //!< motor torque at +voltage_limit_v
  double voltage_limit_v = 10.0;  //!< the amplifier's input range: commands are clamped here
  ComediChannel analog_out;       //!< the torque command
  double output_range_v = 10.0;   //!< the board range to select: [-range, +range] V
  ComediChannel encoder;          //!< a counter subdevice's channel
  uint64_t counts_per_rev = 0;    //!< at the motor shaft, after quadrature decoding
  int direction = 1;              //!< +1, or -1 when the counter counts against the joint
  //! What the counter reads at the joint's zero pose (`hil-bridge --check` shows the
  //! reading); none: the pose the bridge starts in is the zero. Comedi back end only.
  std::optional<int64_t> zero_counts;
  bool index = false;         //!< the counter resets on the encoder's index pulse
  DigitalLine enable;         //!< the amplifier's enable input
  DigitalLine brake_release;  //!< the line that releases the holding brake when active
};

//! The fake back end's plant, per joint, link side.
struct FakePlant {
  std::vector<double> inertia_kgm2;         //!< the load with the reflected rotor [kg m^2]
  std::vector<double> damping_nms_per_rad;  //!< viscous [N m s/rad]
  std::vector<double> start_rad;            //!< the pose it starts in (the counters' zero)
};

enum class BackendKind { kComedi, kFake };

struct BridgeConfig {
  std::string file;  //!< where it was read from, for errors
  std::string robot_name;
  BackendKind backend = BackendKind::kComedi;
  std::string device = "/dev/comedi0";  //!< Comedi: the board's device file
  bool use_calibration = true;          //!< Comedi: its calibration file, when present
  TimingMode timing_mode = TimingMode::kRealtime;
  int64_t control_period_ns = 1'000'000;
  uint32_t watchdog_periods = 20;
  //! Where `hilctl status` and `hilctl watch` reach the bridge (--session overrides it).
  std::string session_endpoint = "ipc:///tmp/hil-bridge-session";
  DigitalLine estop;  //!< active = pressed (the chain open)
  std::vector<BridgeJoint> joints;
  FakePlant fake;  //!< sized to the joints (defaults when the file has no `fake`)
};

// Throws ConfigError naming `path` and the key.
BridgeConfig loadBridgeConfig(const std::string& path);

}  // namespace hil::bridge
