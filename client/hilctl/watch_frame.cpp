#include "hilctl/watch_frame.h"

#include <cmath>
#include <cstdio>

namespace hil::client {
namespace {

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string leaseText(const DaemonStatus& s) {
  return s.controller_connected ? "'" + s.controller_name + "'" : "free";
}

const char* timingText(const DaemonStatus& s) {
  return s.timing_mode == TimingMode::kLockstep ? "lockstep" : "realtime";
}

// "x, y, z" of the flange in mm, or "-" without ground truth.
std::string flangeText(const WatchFrame& f, const char* separator) {
  if (!f.truth) return "-";
  const Eigen::Vector3d mm = f.truth->flange_position_m * 1e3;
  return format("%.3f%s%.3f%s%.3f", mm.x(), separator, mm.y(), separator, mm.z());
}

// The link angles in degrees, one per joint. Joint errors would need the controller's
// targets, which the daemon never sees.
std::string jointText(const WatchFrame& f, const char* separator) {
  if (!f.truth) return "-";
  std::string out;
  for (size_t i = 0; i < f.truth->link_position_rad.size(); ++i) {
    if (i > 0) out += separator;
    out += format("%.3f", f.truth->link_position_rad[i] * 180.0 / M_PI);
  }
  return out;
}

// The recording: where it goes, or why it stopped by itself (a full disk, its size limit).
std::string recordingText(const DaemonStatus& s) {
  if (s.recording) return s.recording_path;
  if (!s.recording_stop_reason.empty()) {
    return (s.recording_failed ? "FAILED: " : "stopped: ") + s.recording_stop_reason;
  }
  return "off";
}

const char* serverText(const DaemonStatus& s) {
  return s.server_kind == ServerKind::kBridge     ? "hil-bridge"
         : s.server_kind == ServerKind::kEmulator ? "hil-emulator"
                                                  : "unknown";
}

std::string lastEventText(const WatchFrame& f) {
  if (!f.last_event) return "-";
  return format("#%llu ", static_cast<unsigned long long>(f.last_event->sequence)) +
         f.last_event->text;
}

// ` event="..."` per event posted since the last frame (quotes in the text left as they are:
// the text never holds one but a controller's name).
std::string eventFields(const WatchFrame& f) {
  std::string out;
  for (const ServerEvent& e : f.new_events) out += " event=\"" + e.text + "\"";
  return out;
}

}  // namespace

std::string faultBitNames(uint32_t word) {
  std::string names;
  const auto add = [&](uint32_t bit, const char* name) {
    if ((word & bit) == 0) return;
    if (!names.empty()) names += '|';
    names += name;
    word &= ~bit;
  };
  add(fault_bit::kWatchdog, "watchdog");
  add(fault_bit::kDriveFault, "drive fault");
  add(fault_bit::kEstop, "e-stop");
  if (word != 0) add(word, format("0x%x", word).c_str());
  return names.empty() ? "none" : names;
}

std::string watchBlock(const WatchFrame& f) {
  const DaemonStatus& s = f.status;
  std::string out;
  out += format("%s (%u joints)  %s  %s  [%s]\n", s.robot_name.c_str(), s.joint_count,
                timingText(s), s.emulator_config_path.c_str(), serverText(s));
  out += format("lease       %s, drives %s\n", leaseText(s).c_str(),
                s.drives_enabled ? "enabled" : "off");
  out += format("sim time    %.3f s  (step %llu)\n", static_cast<double>(s.emulator_time_ns) * 1e-9,
                static_cast<unsigned long long>(s.step));
  out +=
      format("commands    %llu applied, %llu rejected, %.0f %% fresh\n",
             static_cast<unsigned long long>(s.commands_applied),
             static_cast<unsigned long long>(s.commands_rejected), s.command_success_rate * 100.0);
  out += format("watchdog    %llu trips, %llu missed periods\n",
                static_cast<unsigned long long>(s.watchdog_trips),
                static_cast<unsigned long long>(s.missed_periods));
  out += format("fault word  0x%08x (%s)\n", s.fault_word, faultBitNames(s.fault_word).c_str());
  out += "recording   " + recordingText(s) + "\n";
  out += "flange mm   " + flangeText(f, ", ") + "\n";
  out += "joints deg  " + jointText(f, ", ") + "\n";
  out += "last event  " + lastEventText(f) + "\n";
  return out;
}

std::string watchLine(const WatchFrame& f) {
  const DaemonStatus& s = f.status;
  return format("t=%.3fs step=%llu ", static_cast<double>(s.emulator_time_ns) * 1e-9,
                static_cast<unsigned long long>(s.step)) +
         "lease=" + leaseText(s) + " timing=" + timingText(s) +
         format(" applied=%llu watchdog_trips=%llu fault=0x%x(",
                static_cast<unsigned long long>(s.commands_applied),
                static_cast<unsigned long long>(s.watchdog_trips), s.fault_word) +
         faultBitNames(s.fault_word) + ") flange_mm=" + flangeText(f, ",") +
         " joints_deg=" + jointText(f, ",") + " recording=" + recordingText(s) +
         " server=" + serverText(s) + eventFields(f);
}

}  // namespace hil::client
