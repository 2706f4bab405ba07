// The recording of one actuator: its files, its sequence-gap count and its provenance.
//
// - Telemetry that arrives before the actuator's Status waits (up to status_wait_ns, or
//   kMaxWaitingSamples samples) so the first file can carry the provenance; if no Status
//   comes, the file is opened with "unknown" provenance.
// - A Status whose provenance or tuning differs from the current file's header starts a new
//   file, so that each header is true for every row below it.
// - Rotation: a new file (same header, next index) before a row that would take the file
//   past rotate_bytes, or once the file is rotate_ns old. Never an empty file.
// - Gaps are counted on the rows as they are written: the count describes the files exactly.
// - Silence: no telemetry for kSilence_ns once some came is a notice ("silent"), and so is its
//   return ("back after 5.6 s"); the silences are counted in the summary.
// - Two sources (two services publishing this actuator id, a wiring mistake): their rows would
//   interleave in one file, so the recording stops at the first sign of it (a notice says why
//   and who) and takes no more rows; the files so far hold one source only.
//
// Files: <prefix>actuator<id>-<index, 3 digits>.csv. Not real-time; times are the caller's
// monotonic clock (simulated in tests).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "isa/idl/types.hpp"
#include "isa/record/header_block.hpp"
#include "isa/record/recording_file.hpp"
#include "isa/record/sequence_tracker.hpp"
#include "isa/record/telemetry_csv.hpp"

namespace isa::record {

struct RotationPolicy {
  std::uint64_t max_bytes = 0;       // 0: no rotation by size
  std::int64_t max_duration_ns = 0;  // 0: no rotation by duration
};

struct RecordingOptions {
  std::string output_prefix;  // prepended to every file name, e.g. "out/run1-"
  RotationPolicy rotation;
  FlushPolicy flush;
  std::int64_t status_wait_ns = 1'000'000'000;
  RecordingInfo info;
};

struct ActuatorSummary {
  std::uint32_t actuator_id = 0;
  std::string actuator_name;  // empty if no Status was seen
  SequenceStats sequence;
  std::vector<std::string> files;
  std::uint64_t silences = 0;  // times the telemetry stopped for kSilence_ns or longer
  std::string conflict;        // why recording stopped (two sources), empty if it did not
};

class ActuatorRecording {
 public:
  // At 1 kHz, two seconds of telemetry waiting for a Status.
  static constexpr std::size_t kMaxWaitingSamples = 2000;
  // No telemetry this long (1000 samples at 1 kHz) once some came: the source went silent.
  static constexpr std::int64_t kSilence_ns = 1'000'000'000;

  ActuatorRecording(std::uint32_t actuator_id, const RecordingOptions& options);

  void on_status(const isa_v2_Status& status, std::int64_t now_ns);
  void on_telemetry(const isa_v2_Telemetry& sample, std::int64_t now_ns);
  // The end of the wait for Status, and the periodic flush.
  void poll(std::int64_t now_ns);
  // Writes what waits (with unknown provenance if it must), flushes and closes.
  void finish(std::int64_t now_ns);

  // Two sources publish this actuator id (`who`: which): stops the recording (once).
  void on_conflict(const std::string& who, std::int64_t now_ns);

  ActuatorSummary summary() const;
  // What happened that people should be told (silent, back, stopped), oldest first; cleared.
  std::vector<std::string> take_notices();

 private:
  void open_next_file(std::int64_t now_ns);
  void write_waiting(std::int64_t now_ns);
  void write(const isa_v2_Telemetry& sample, std::int64_t now_ns);
  bool rotation_due(std::size_t row_bytes, std::int64_t now_ns) const;
  template <class... Values>
  void notice(const char* format, Values... values);

  std::uint32_t actuator_id_;
  const RecordingOptions& options_;
  std::optional<isa_v2_Status> status_;       // the latest Status seen
  std::optional<isa_v2_Status> file_status_;  // what the open file's header states
  std::unique_ptr<RecordingFile> file_;
  std::vector<isa_v2_Telemetry> waiting_;  // telemetry before the first file is open
  std::int64_t waiting_since_ns_ = 0;
  unsigned next_file_index_ = 0;
  SequenceTracker sequence_;
  RowBuilder row_;
  std::vector<std::string> files_;
  std::int64_t last_sample_ns_ = -1;  // when the latest telemetry came (-1: none yet)
  bool silent_ = false;
  std::uint64_t silences_ = 0;
  std::string conflict_;
  std::vector<std::string> notices_;
};

}  // namespace isa::record
