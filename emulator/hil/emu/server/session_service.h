#pragma once
// What the session requests do to the emulator, on the loop thread, one function per
// request. It sees the request already parsed and prepared (SessionJob); the socket, the
// parsing and the serialization are the session channel's.
#include <array>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

#include "hil/drive/drive_channel.h"
#include "hil/drive/event_log.h"
#include "hil/emu/server/daemon_stats.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/emu/server/session_job.h"
#include "hil/emu/server/telemetry.h"

namespace hil::emu {

using drive::EventKind;
using drive::EventLog;

// A scenario the daemon would not load, with the reason (a config error names the file
// and the key).
class ScenarioRefused : public std::runtime_error {
 public:
  ScenarioRefused(ErrorCode code, const std::string& what)
      : std::runtime_error(what), code_(code) {}
  ErrorCode code() const { return code_; }

 private:
  ErrorCode code_;
};

// What the session channel counts (written by its thread, read for status).
struct SessionCounters {
  std::atomic<uint64_t> malformed{0};
  std::atomic<uint64_t> replies_dropped{0};  // the peer was not reading: nothing was built
  std::array<std::atomic<uint64_t>, kErrorCodeCount> errors{};
};

class SessionService {
 public:
  SessionService(EmulatorCore& core, const drive::DriveChannel& drive, const DaemonStats& stats,
                 Telemetry& telemetry, const SessionCounters& counters)
      : core_(&core), drive_(&drive), stats_(stats), telemetry_(&telemetry), counters_(counters) {}
  // Loads the scenario at a path or throws ScenarioRefused; the daemon provides it.
  // Scenario resets are posted here (null: not logged).
  void setEventLog(EventLog* events) { events_ = events; }
  void setScenarioLoader(std::function<void(const std::string&)> loader) {
    loader_ = std::move(loader);
  }
  // After a scenario load: the new core and channels.
  void rebind(EmulatorCore& core, const drive::DriveChannel& drive, Telemetry& telemetry) {
    core_ = &core, drive_ = &drive, telemetry_ = &telemetry;
  }
  // Carries out the request and fills the reply (or its error); what changes the
  // emulator goes into a running recording with its outcome.
  void execute(SessionJob& job);

 private:
  void serve(SessionJob& job);
  void serveStatus(v1::StatusReply& out) const;
  void serveReset(const v1::ResetRequest& req, v1::SessionReply& rep);
  void serveGroundTruth(const v1::GroundTruthRequest& req, SessionJob& job) const;
  void serveWrench(SessionJob& job);
  void serveProbe(const v1::SetProbeRequest& req, v1::SessionReply& rep);
  void serveStartRecording(const v1::StartRecordingRequest& req, v1::SessionReply& rep);
  void serveFaultSchedule(const v1::SetFaultScheduleRequest& req, v1::SessionReply& rep);
  void serveLoadScenario(const v1::LoadScenarioRequest& req, v1::SessionReply& rep);
  void serveTelemetrySnapshot(v1::SessionReply& rep) const;
  void fillRecording(v1::RecordingReply& r) const;

  EmulatorCore* core_;
  const drive::DriveChannel* drive_;
  const DaemonStats& stats_;
  Telemetry* telemetry_;
  const SessionCounters& counters_;
  std::function<void(const std::string&)> loader_;
  EventLog* events_ = nullptr;
};

}  // namespace hil::emu
