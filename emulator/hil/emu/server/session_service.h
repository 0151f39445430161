#pragma once
// What the session requests do to the emulator, on the loop thread, one function per
// request: the emulator's handler of the shared session channel (hil/session). It sees
// the request already parsed into plain types (hil/session/session_requests.h) and
// prepared (SessionJob); the socket, the protobuf and the serialization are the channel's.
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
  // One overload per request (session_requests.h); std::monostate: none known.
  void serve(std::monostate, session::Reply& rep);
  void serve(const session::StatusQuery&, session::Reply& rep) { rep = status(); }
  void serve(const session::ResetRequest& req, session::Reply& rep);
  void serve(const session::PayloadRequest& req, session::Reply& rep);
  void serve(const session::TruthQuery& req, session::Reply& rep);
  void serve(const session::WrenchRequest& req, session::Reply& rep);
  void serve(const session::ProbeRequest& req, session::Reply& rep);
  void serve(const session::StartRecordingRequest& req, session::Reply& rep);
  void serve(const session::StopRecordingRequest&, session::Reply& rep);
  void serve(const session::TelemetrySnapshotQuery&, session::Reply& rep);
  void serve(const session::LoadScenarioRequest& req, session::Reply& rep);
  void serve(const session::FaultScheduleRequest& req, session::Reply& rep);
  void serve(const session::EventsQuery& req, session::Reply& rep);
  void serve(const session::RestoreSnapshotRequest& req, session::Reply& rep);
  DaemonStatus status() const;
  RecordingState recordingState() const;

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
