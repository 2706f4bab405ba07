// The recorder: Telemetry and Status samples in, one recording per actuator out (see
// actuator_recording.hpp for the files, the gap count and the provenance). Knows nothing of
// DDS: the program feeds it what its readers take (main.cpp), tests feed it directly.
//
// Not real-time; times are the caller's monotonic clock in ns (simulated in tests).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "isa/record/actuator_recording.hpp"

namespace isa::record {

class Recorder {
 public:
  // `actuators`: the ids to record; empty: every actuator seen.
  Recorder(RecordingOptions options, std::set<std::uint32_t> actuators);
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void on_status(const isa_v2_Status& status, std::int64_t now_ns);
  void on_telemetry(const isa_v2_Telemetry& sample, std::int64_t now_ns);
  void poll(std::int64_t now_ns);
  // Two sources publish `actuator_id` (see ActuatorRecording::on_conflict).
  void on_conflict(std::uint32_t actuator_id, const std::string& who, std::int64_t now_ns);
  // Every recording's notices, oldest first per actuator; cleared.
  std::vector<std::string> take_notices();
  void finish(std::int64_t now_ns);

  // One entry per actuator seen, by id.
  std::vector<ActuatorSummary> summary() const;

 private:
  // The recording of `actuator_id`, or null if it is not to be recorded.
  ActuatorRecording* recording(std::uint32_t actuator_id);

  const RecordingOptions options_;  // the recordings refer to it
  const std::set<std::uint32_t> actuators_;
  std::map<std::uint32_t, ActuatorRecording> recordings_;
};

}  // namespace isa::record
