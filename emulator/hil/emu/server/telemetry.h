#pragma once
// What the daemon tells the world about every period, besides the controller's
// feedback: a PUB stream of sequenced PeriodRecords that any number of observers may
// follow (PUB never blocks: a slow observer loses frames and sees the gap in the
// sequence), the latest record for late joiners, and the recording, if one runs.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "hil/drive/drive_backend.h"
#include "hil/net/socket_factory.h"

#include "hil/emu/server/emulator_core.h"
#include "hil/emu/server/recorder.h"
#include "hil/wire/error_code.h"

namespace hil::emu {

using drive::DriveEventKind;

class Telemetry : public drive::DriveObserver {
 public:
  // `endpoint` empty: no stream (recording and snapshots still work).
  Telemetry(zmq::context_t& ctx, const std::string& endpoint, const EmulatorCore& core,
            std::string config_path, uint32_t watchdog_periods, int batch = 50,
            const net::Security& security = {});
  ~Telemetry();

  // After every period (lockstep and realtime alike).
  void onPeriod() override;
  // Sends what the stream holds back (at most `batch` periods are held; lockstep calls
  // this when the drive channel goes quiet, so that the last periods are not kept).
  void flush();
  void onDrive(DriveEventKind kind, const std::string& client, const WireError* error,
               std::span<const uint8_t> raw) override;
  // A session request that changes the emulator, as received, and its outcome.
  void onSession(std::span<const uint8_t> request, bool ok, const std::string& error);

  // Throws std::runtime_error naming the file if it cannot be created.
  void startRecording(const std::string& path, const RecordingLimits& limits = {});
  void stopRecording() { recorder_.close(); }
  const Recorder& recorder() const { return recorder_; }
  Recorder& recorder() { return recorder_; }

  const std::string& endpoint() const { return endpoint_; }
  zmq::socket_t* socket() { return pub_.get(); }  // null without a stream
  const std::string& configPath() const { return config_path_; }
  uint64_t sequence() const { return sequence_; }
  // The latest period as a serialized PeriodRecord (empty before the first period).
  std::span<const uint8_t> latest() const { return {latest_.data(), latest_size_}; }

 private:
  std::string recordingHeader(uint32_t part) const;
  std::vector<std::string> partStart(uint32_t part) const;
  std::span<const uint8_t> partState(uint32_t part);
  void reserveSnapshot();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  const EmulatorCore& core_;
  std::string endpoint_, config_path_;
  std::string config_yaml_;  // read when a recording starts: every part carries the same
  uint32_t watchdog_periods_;
  std::unique_ptr<zmq::socket_t> pub_;
  Recorder recorder_;
  uint64_t sequence_ = 0;
  std::array<uint8_t, 8192> latest_{};
  size_t latest_size_ = 0;
  int batch_, batched_ = 0;
  std::vector<uint8_t> batch_bytes_;  // a TelemetryBatch being filled; reserved up front
  size_t batch_size_ = 0;
  // A part's EmulatorSnapshot entry, taken in the period that began the part: reserved
  // while no period runs (a recording's start, a session change) for the largest state.
  std::vector<uint8_t> snapshot_state_, snapshot_entry_;
};

}  // namespace hil::emu
