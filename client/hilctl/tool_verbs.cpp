// The verbs for recordings (start, stop, export, replay) and keys.
#include <unistd.h>

#include <filesystem>

#include "hil/net/curve_keys.h"
#include "hil/session/session_convert.h"
#include "hil/util/child_process.h"
#include "hilctl/mcap_export.h"
#include "hilctl/recording_reader.h"
#include "hilctl/recording_tools.h"
#include "hilctl/session_verbs.h"

namespace hil::client {
namespace {

nlohmann::json recordingJson(const RecordingState& r) {
  return {{"recording", r.recording},
          {"path", r.path},
          {"entries", r.entries},
          {"bytes", r.bytes},
          {"part", r.part},
          {"part_path", r.part_path},
          {"stop_reason", r.stop_reason}};
}

class RecordVerb : public Verb {
 public:
  const char* name() const override { return "record"; }
  const char* help() const override { return "recordings: start, stop, export"; }
  void options(CLI::App& s) override {
    s.require_subcommand(1);
    start_ = s.add_subcommand("start", "record everything from now to a file");
    start_->add_option("path", path_, "file on the daemon's machine")->required();
    start_
        ->add_option("--max-size", max_size_,
                     "a part ends at this size (bytes; 64MB, 1GB...; 0: no limit); without "
                     "--rotate the recording then stops")
        ->transform(CLI::AsSizeValue(true));  // kB = 1000, KiB = 1024, as everywhere
    start_->add_flag("--rotate", rotate_,
                     "at --max-size go on in a new part (run.hilrec, run.1.hilrec, ...), each "
                     "with its own header");
    start_->add_option("--keep-parts", keep_parts_, "--rotate: keep only the newest N parts");
    stop_ = s.add_subcommand("stop", "stop and close the recording");
    export_ = s.add_subcommand("export", "a recording's periods as CSV, or all of it as MCAP");
    export_->add_option("recording", path_, "recording file")->required()->check(CLI::ExistingFile);
    auto* out = export_->add_option_group("output", "one of");
    out->add_option("--csv", csv_, "CSV file to write");
    out->add_option("--mcap", mcap_,
                    "MCAP file to write: hil-web's channels and schemas (Foxglove)");
    out->require_option(1);
  }
  int run(const GlobalOptions& g) override {
    if (*export_) return exportRecording(g);
    v3::SessionRequest req;
    if (*start_) {
      auto* start = req.mutable_start_recording();
      start->set_path(std::filesystem::absolute(path_).string());
      start->set_max_size_bytes(max_size_);
      start->set_rotate(rotate_);
      start->set_keep_parts(keep_parts_);
    } else {
      req.mutable_stop_recording();
    }
    const nlohmann::json j = recordingJson(fromProto(DaemonLink(g)->call(req).recording()));
    print(g, j, "recording " + j.dump());
    return 0;
  }

 private:
  int exportRecording(const GlobalOptions& g) {
    if (!mcap_.empty()) {
      const auto j = exportMcap(path_, mcap_, executableDir());
      print(g, j,
            "exported " + j.value("periods", nlohmann::json(0)).dump() + " periods to " + mcap_);
      return 0;
    }
    const auto r = exportCsv(path_, csv_);
    const nlohmann::json j{{"periods", r.periods},
                           {"drive_events", r.drive_events},
                           {"session_events", r.session_events},
                           {"truncated", r.truncated},
                           {"csv", csv_}};
    print(g, j,
          "exported " + std::to_string(r.periods) + " periods to " + csv_ +
              (r.truncated ? " (the recording's tail was cut)" : ""));
    return 0;
  }
  CLI::App *start_ = nullptr, *stop_ = nullptr, *export_ = nullptr;
  std::string path_, csv_, mcap_;
  uint64_t max_size_ = 0;
  bool rotate_ = false;
  uint32_t keep_parts_ = 0;
};

// Why nothing replayed: the state a replay starts from is a snapshot's or a reset's, and
// a recording from before snapshots (or a cut one) holds neither before its traffic.
std::string noResetText(const ReplayResult& r) {
  if (r.part > 0) {
    return "part " + std::to_string(r.part) + " starts mid-run at step " +
           std::to_string(r.first_step) +
           " and holds neither a snapshot (recordings made before snapshots have none) nor a "
           "reset: the emulator's state at its start is not in the file";
  }
  return "no reset before the drive traffic (start recording, then reset: a replay starts "
         "from the state a reset defines)";
}

class ReplayVerb : public Verb {
 public:
  const char* name() const override { return "replay"; }
  const char* help() const override {
    return "feed a lockstep recording's commands to a fresh daemon; exit 1 unless every "
           "feedback frame is bit-identical, 3 if the recording is cut short (without "
           "--allow-truncated)";
  }
  void options(CLI::App& s) override {
    s.add_option("recording", path_, "recording file")->required()->check(CLI::ExistingFile);
    s.add_option("--out", dir_, "folder for the replay daemon's log");
    s.add_flag("--allow-truncated", allow_truncated_,
               "replay a recording whose tail was cut (by a SIGKILL) up to its last whole entry");
  }
  int run(const GlobalOptions& g) override {
    // A cut recording replays only its prefix: a bit-identical verdict on it would say
    // less than it seems to, so it takes a choice.
    if (!allow_truncated_ && recordingTruncated(path_)) {
      printError(g, "truncated_recording",
                 path_ + " ends in a partial entry (cut short); --allow-truncated replays it " +
                     "up to its last whole entry");
      return kExitTruncated;
    }
    const bool temp_dir = dir_.empty();
    if (temp_dir) {
      dir_ =
          (std::filesystem::temp_directory_path() / ("hilctl-replay-" + std::to_string(::getpid())))
              .string();
    }
    const auto r = replay(path_, executableDir(), dir_);
    // A default folder holds only the replaying daemon's log: kept where it may tell why.
    std::error_code ec;
    if (temp_dir && r.ok()) std::filesystem::remove_all(dir_, ec);
    nlohmann::json j{{"periods", r.periods},
                     {"identical", r.identical},
                     {"bit_identical", r.ok()},
                     {"first_mismatch", r.first_mismatch},
                     {"first_mismatch_sequence", r.first_mismatch_sequence},
                     {"skipped_before_reset", r.skipped_before_reset},
                     {"truncated", r.truncated},
                     {"part", r.part},
                     {"first_step", r.first_step},
                     {"restored_from_snapshot", r.restored_from_snapshot},
                     {"snapshot_step", r.snapshot_step}};
    std::string text = "replay: " + std::to_string(r.identical) + " of " +
                       std::to_string(r.periods) + " feedback frames bit-identical";
    if (!r.ok()) {
      const std::string why = r.periods == 0 ? noResetText(r) : r.first_mismatch;
      j["why"] = why;
      text +=
          "; first difference at period " + std::to_string(r.first_mismatch_sequence) + ": " + why;
      text += " (the replaying daemon's log is in " + dir_ + ")";
    }
    print(g, j, text);
    return r.ok() ? 0 : 1;
  }

 private:
  static constexpr int kExitTruncated = 3;
  std::string path_, dir_;
  bool allow_truncated_ = false;
};

class KeygenVerb : public Verb {
 public:
  const char* name() const override { return "keygen"; }
  const char* help() const override {
    return "make a CURVE key pair: NAME.key (keep it) and NAME.pub (give it away)";
  }
  void options(CLI::App& s) override {
    s.add_option("name", name_, "file name without extension")->required();
  }
  int run(const GlobalOptions& g) override {
    const auto k = net::generateCurveKeyPair();
    net::writeCurveKeyFiles(name_, k);
    print(g,
          {{"key_file", name_ + ".key"}, {"public_file", name_ + ".pub"}, {"public", k.public_z85}},
          "wrote " + name_ + ".key (secret, 0600) and " + name_ + ".pub (public: " + k.public_z85 +
              ")");
    return 0;
  }

 private:
  std::string name_;
};

}  // namespace

std::unique_ptr<Verb> recordVerb() {
  return std::make_unique<RecordVerb>();
}
std::unique_ptr<Verb> replayVerb() {
  return std::make_unique<ReplayVerb>();
}
std::unique_ptr<Verb> keygenVerb() {
  return std::make_unique<KeygenVerb>();
}

}  // namespace hil::client
