#pragma once
// What the session requests do to the emulator, on the loop thread, one function per
// request: the emulator's handler of the shared session channel (hil/session). It sees
// the request already parsed and prepared (SessionJob); the socket, the parsing and the
// serialization are the channel's.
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
#include "hil/session/session_channel.h"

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

using session::SessionCounters;
using session::SessionExchange;

class SessionService : public session::SessionHandler {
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
  void prepare(SessionExchange& x) override { job_.prepare(x.request); }
  // Carries out the request and fills the reply (or its error); what changes the
  // emulator goes into a running recording with its outcome.
  void execute(SessionExchange& x) override;
  void finish(SessionExchange& x) override { job_.finish(x.reply); }

 private:
  void serve(SessionExchange& x);
  void serveStatus(v3::StatusReply& out) const;
  void serveReset(const v3::ResetRequest& req, v3::SessionReply& rep);
  void serveGroundTruth(const v3::GroundTruthRequest& req, v3::SessionReply& rep);
  void serveWrench(SessionExchange& x);
  void serveProbe(const v3::SetProbeRequest& req, v3::SessionReply& rep);
  void serveStartRecording(const v3::StartRecordingRequest& req, v3::SessionReply& rep);
  void serveFaultSchedule(const v3::SetFaultScheduleRequest& req, v3::SessionReply& rep);
  void serveLoadScenario(const v3::LoadScenarioRequest& req, v3::SessionReply& rep);
  void serveRestoreSnapshot(const v3::RestoreSnapshotRequest& req, v3::SessionReply& rep);
  void serveTelemetrySnapshot(v3::SessionReply& rep) const;
  void fillRecording(v3::RecordingReply& r) const;

  EmulatorCore* core_;
  const drive::DriveChannel* drive_;
  const DaemonStats& stats_;
  Telemetry* telemetry_;
  const SessionCounters& counters_;
  std::function<void(const std::string&)> loader_;
  EventLog* events_ = nullptr;
  SessionJob job_;  // the emulator's share of the request in hand
};

}  // namespace hil::emu
