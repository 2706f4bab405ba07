// The header block at the top of every recording file: comment lines "# key: value" with the
// provenance (what produced the data: service version, git revision, plant parameter file),
// the actuator, the tuning in force, the recorder's version and start time, the meaning of
// the enum and bit columns; then the column header row (telemetry_csv.hpp).
//
// The provenance comes from the actuator's Status. Without one (none arrived in time) every
// provenance and tuning value reads "unknown".
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "isa/idl/types.hpp"

namespace isa::record {

struct RecordingInfo {
  std::string recorder_version;  // "isa-record 0.1.0 (git abc123)"
  std::string start_time_utc;    // when the recording started, ISO 8601
};

std::string header_block(std::uint32_t actuator_id, const std::optional<isa_v2_Status>& status,
                         const RecordingInfo& info, unsigned file_index);

// True when two Status samples name the same provenance and tuning (what the header states):
// a file's header stays true for all its rows only while this holds.
bool same_provenance(const isa_v2_Status& a, const isa_v2_Status& b);

}  // namespace isa::record
