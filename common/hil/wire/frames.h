#pragma once
// Plain, fixed-size drive-channel frames: what the physics and control cores see.
// The protobuf types of proto/hil/v1 stay behind drive_codec.h.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hil {

inline constexpr int kMaxJoints = 8;
// Trackers fixed to the worktable (T2-T4 of the DOB-DPF paper's Fig. 8).
inline constexpr int kMaxWorktableTrackers = 3;
inline constexpr uint32_t kProtocolVersion = 1;

enum class TimingMode { kLockstep, kRealtime };

// Per-joint status word bits (mirror hil.v1.DriveStatusBit).
namespace status_bit {
inline constexpr uint32_t kEnabled = 1;
inline constexpr uint32_t kSaturated = 2;
inline constexpr uint32_t kWatchdog = 4;
inline constexpr uint32_t kFault = 8;
inline constexpr uint32_t kBrake = 16;
inline constexpr uint32_t kEstop = 32;
}  // namespace status_bit

// Latched faults of the drive interface (mirror hil.v1.FaultWordBit).
namespace fault_bit {
inline constexpr uint32_t kWatchdog = 1;
inline constexpr uint32_t kDriveFault = 2;
inline constexpr uint32_t kEstop = 4;
}  // namespace fault_bit

struct DriveCommandFrame {
  uint64_t sequence = 0;
  int64_t controller_time_ns = 0;
  bool enable = false;
  bool fault_reset = false;  // clears latched faults whose cause is gone
  int joint_count = 0;
  std::array<double, kMaxJoints> voltage{};
};

struct TrackerFrame {
  bool valid = false;
  int64_t sample_time_ns = 0;
  std::array<double, 3> position_m{};
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};
};

// A displacement probe's reading (the DOB-DPF paper's capacitance sensor).
struct ProbeFrame {
  bool valid = false;  // false without a probe, or beyond its range
  double gap_m = 0.0;  // change of the gap since the probe was set
};

struct DriveFeedbackFrame {
  uint64_t sequence = 0;
  int64_t emulator_time_ns = 0;
  int joint_count = 0;
  std::array<int64_t, kMaxJoints> encoder_counts{};
  std::array<uint32_t, kMaxJoints> status{};
  TrackerFrame tracker;  // T1, on the flange
  int worktable_count = 0;
  std::array<TrackerFrame, kMaxWorktableTrackers> worktable{};
  ProbeFrame probe;
  uint32_t fault_word = 0;  // fault_bit
};

struct HelloInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string client_name;
};

struct JointDriveInfo {
  std::string name;
  uint64_t encoder_counts_per_rev = 0;
  double gear_ratio = 1.0;
  double rated_torque_nm = 0.0;
  double voltage_limit_v = 10.0;
};

struct HandshakeInfo {
  uint32_t protocol_version = kProtocolVersion;
  std::string robot_name;
  std::vector<JointDriveInfo> joints;
  int64_t control_period_ns = 1'000'000;
  TimingMode timing_mode = TimingMode::kLockstep;
  uint32_t watchdog_periods = 0;
  uint32_t fault_word = 0;  // fault_bit latched now: a new controller must reset them
};

}  // namespace hil
