#pragma once
// `hilctl record export` and `hilctl replay`.
#include <string>

namespace hil::client {

struct ExportResult {
  uint64_t periods = 0, drive_events = 0, session_events = 0;
  bool truncated = false;
};

// One CSV row per period: sequence, step, time, command, feedback, ground truth.
ExportResult exportCsv(const std::string& recording, const std::string& csv);

struct ReplayResult {
  uint64_t periods = 0;    // commands replayed
  uint64_t identical = 0;  // feedback frames bit-identical to the recorded ones
  uint64_t first_mismatch_sequence = 0;
  std::string first_mismatch;  // what differed
  uint64_t skipped_before_reset = 0;
  bool truncated = false;
  uint32_t part = 0;        // of a rotated recording (0: its first part, or not rotated)
  uint64_t first_step = 0;  // the step the recording (or part) starts at
  bool restored_from_snapshot = false;  // the part's EmulatorSnapshot was restored
  uint64_t snapshot_step = 0;
  bool ok() const { return periods > 0 && identical == periods; }
};

// Starts a private lockstep daemon from the recording's own config, re-issues the
// recording's session events in order and, from its snapshot (EmulatorSnapshot) or its
// first reset on (the state is known from there), its drive traffic, comparing every
// feedback frame with the recorded one. Any part of a rotated recording replays alone:
// each starts with a snapshot. A recording from before snapshots replays from its first
// reset on.
ReplayResult replay(const std::string& recording, const std::string& bin_dir,
                    const std::string& work_dir);

}  // namespace hil::client
