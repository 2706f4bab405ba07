// Test support: reads an isa-record CSV file back, strictly (every row must have every
// column, every cell must be a number, the file must end on a row boundary).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "isa/idl/types.hpp"

namespace isa::record::test {

struct ParsedRecording {
  std::map<std::string, std::string> header;  // "# key: value" lines
  std::vector<std::string> columns;           // the header row's cells
  std::vector<std::vector<double>> rows;      // data rows, every cell parsed
  std::vector<std::uint64_t> sequence_numbers;
  std::vector<std::string> problems;  // empty: the file is complete and well formed
  std::uint64_t size_bytes = 0;
};

ParsedRecording parse_recording(const std::string& path);

// Telemetry with every field set from `sequence_number` by a fixed pattern, so that a row can
// be checked against the sample that was sent.
isa_v2_Telemetry patterned_telemetry(std::uint32_t actuator_id, std::uint64_t sequence_number);

// The row `patterned_telemetry(...)` should produce, cell by cell, as doubles.
std::vector<double> patterned_row(std::uint32_t actuator_id, std::uint64_t sequence_number);

// A Status with recognisable provenance and tuning.
isa_v2_Status test_status(std::uint32_t actuator_id);

// Missing sequence numbers between consecutive rows (restarts ignored): lost and gaps.
struct FileGaps {
  std::uint64_t lost = 0;
  std::uint64_t gaps = 0;
};
FileGaps count_file_gaps(const std::vector<std::uint64_t>& sequence_numbers);

}  // namespace isa::record::test
