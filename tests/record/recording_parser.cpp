#include "recording_parser.hpp"

#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

namespace isa::record::test {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool parse_number(const std::string& text, double& value) {
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

bool parse_integer(const std::string& text, std::uint64_t& value) {
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

void copy_text(char* destination, std::size_t size, const char* text) {
  std::strncpy(destination, text, size - 1);
  destination[size - 1] = '\0';
}

}  // namespace

ParsedRecording parse_recording(const std::string& path) {
  ParsedRecording parsed;
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    parsed.problems.push_back("cannot open " + path);
    return parsed;
  }
  std::stringstream content;
  content << file.rdbuf();
  const std::string text = content.str();
  parsed.size_bytes = text.size();
  if (text.empty() || text.back() != '\n') parsed.problems.push_back("does not end in a newline");

  std::stringstream lines(text);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(lines, line)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (line.starts_with("# ")) {
      if (!parsed.columns.empty())
        parsed.problems.push_back(where + "comment after the header row");
      const std::size_t colon = line.find(": ");
      if (colon == std::string::npos) {
        parsed.problems.push_back(where + "comment without \": \"");
        continue;
      }
      parsed.header[line.substr(2, colon - 2)] = line.substr(colon + 2);
      continue;
    }
    if (parsed.columns.empty()) {
      parsed.columns = split(line);
      continue;
    }
    const std::vector<std::string> cells = split(line);
    if (cells.size() != parsed.columns.size()) {
      parsed.problems.push_back(where + std::to_string(cells.size()) + " cells, expected " +
                                std::to_string(parsed.columns.size()));
      continue;
    }
    std::vector<double> row(cells.size());
    bool numbers = true;
    for (std::size_t i = 0; i < cells.size(); ++i)
      numbers = numbers && parse_number(cells[i], row[i]);
    std::uint64_t sequence = 0;
    if (!numbers || !parse_integer(cells[1], sequence)) {
      parsed.problems.push_back(where + "a cell is not a number: " + line);
      continue;
    }
    parsed.rows.push_back(std::move(row));
    parsed.sequence_numbers.push_back(sequence);
  }
  if (parsed.columns.empty()) parsed.problems.push_back(path + ": no header row");
  return parsed;
}

isa_v2_Telemetry patterned_telemetry(std::uint32_t actuator_id, std::uint64_t sequence_number) {
  const double k = static_cast<double>(sequence_number);
  isa_v2_Telemetry t{};
  t.actuator_id = actuator_id;
  t.sequence_number = sequence_number;
  t.sample_time_ns = static_cast<std::int64_t>(sequence_number) * 1'000'000;
  t.plant_time_s = k * 1e-3;
  t.piston_position_m = 0.1 + 1e-7 * k / 3.0;  // not exactly representable: tests round trip
  t.position_sample_count = static_cast<std::uint32_t>(sequence_number);
  t.spool_position_m = -1e-4 / (k + 7.0);
  t.force_N = 100.0 + k / 7.0;
  t.supply_pressure_Pa = 2.0e7 - k;
  t.return_pressure_Pa = 1.0e5 + k / 11.0;
  t.chamber_pressure_1_Pa = 1.0e7 + k / 13.0;
  t.chamber_pressure_2_Pa = 9.0e6 - k / 17.0;
  t.motor_current_A = 0.01 * k / 19.0;
  t.sensor_saturation = static_cast<std::uint32_t>(sequence_number % 256);
  t.estimated_position_m = t.piston_position_m + 1e-9;
  t.estimated_velocity_m_s = 1e-3 / (k + 1.0);
  t.estimated_acceleration_m_s2 = -k / 23.0;
  t.estimated_mass_ratio = 1.0 + k * 1e-6;
  t.demand_position_m = 0.1 + (sequence_number / 500 % 2 == 0 ? 0.0 : 0.004);
  t.demand_velocity_m_s = k / 29.0;
  t.demand_acceleration_m_s2 = k / 31.0;
  t.demand_jerk_m_s3 = k / 37.0;
  t.controller_kind = static_cast<isa_v2_ControllerKind>(sequence_number % 2);
  t.spool_command_m = 1e-5 / (k + 3.0);
  t.transfer_offset_m = 1e-6 / 3.0;
  t.surface_m_s2 = -k / 41.0;
  t.boundary_layer_m_s2 = 1.0 + k / 43.0;
  t.switching_gain_m_s3 = k / 47.0;
  t.equivalent_control_m_s3 = -k / 53.0;
  t.inversion_region = static_cast<std::uint8_t>(sequence_number % 7);
  t.state = static_cast<isa_v2_ActuatorState>(sequence_number % 6);
  t.active_faults = static_cast<std::uint32_t>(sequence_number % 2048);
  t.limit_flags = static_cast<std::uint32_t>(sequence_number % 8);
  return t;
}

std::vector<double> patterned_row(std::uint32_t actuator_id, std::uint64_t sequence_number) {
  const isa_v2_Telemetry t = patterned_telemetry(actuator_id, sequence_number);
  return {static_cast<double>(t.actuator_id),
          static_cast<double>(t.sequence_number),
          static_cast<double>(t.sample_time_ns),
          t.plant_time_s,
          t.piston_position_m,
          static_cast<double>(t.position_sample_count),
          t.spool_position_m,
          t.force_N,
          t.supply_pressure_Pa,
          t.return_pressure_Pa,
          t.chamber_pressure_1_Pa,
          t.chamber_pressure_2_Pa,
          t.motor_current_A,
          static_cast<double>(t.sensor_saturation),
          t.estimated_position_m,
          t.estimated_velocity_m_s,
          t.estimated_acceleration_m_s2,
          t.estimated_mass_ratio,
          t.demand_position_m,
          t.demand_velocity_m_s,
          t.demand_acceleration_m_s2,
          t.demand_jerk_m_s3,
          static_cast<double>(t.controller_kind),
          t.spool_command_m,
          t.transfer_offset_m,
          t.surface_m_s2,
          t.boundary_layer_m_s2,
          t.switching_gain_m_s3,
          t.equivalent_control_m_s3,
          static_cast<double>(t.inversion_region),
          static_cast<double>(t.state),
          static_cast<double>(t.active_faults),
          static_cast<double>(t.limit_flags)};
}

isa_v2_Status test_status(std::uint32_t actuator_id) {
  isa_v2_Status s{};
  s.actuator_id = actuator_id;
  copy_text(s.actuator_name, sizeof s.actuator_name, "left_knee");
  s.state = isa_v2_STATE_DISABLED;
  s.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  s.demand_source = isa_v2_DEMAND_LINEAR_FILTER;
  s.smc = {282.74333882308139, 500.0, 1.48, 0.32, isa_v2_INVERSION_PIECEWISE};
  s.linear = {0.7, 1.0471975511965976, true};
  s.backend = isa_v2_BACKEND_SIMULATED;
  copy_text(s.service_version, sizeof s.service_version, "9.8.7");
  copy_text(s.git_revision, sizeof s.git_revision, "abc1234-dirty");
  copy_text(s.plant_parameter_file, sizeof s.plant_parameter_file, "/etc/isa/plant.yaml");
  return s;
}

FileGaps count_file_gaps(const std::vector<std::uint64_t>& sequence_numbers) {
  FileGaps gaps;
  for (std::size_t i = 1; i < sequence_numbers.size(); ++i) {
    if (sequence_numbers[i] > sequence_numbers[i - 1] + 1) {
      ++gaps.gaps;
      gaps.lost += sequence_numbers[i] - sequence_numbers[i - 1] - 1;
    } else if (sequence_numbers[i] < sequence_numbers[i - 1] && sequence_numbers[i] > 1) {
      ++gaps.gaps;  // a restart whose new run (numbered from 1) began before the file saw it
      gaps.lost += sequence_numbers[i] - 1;
    }
  }
  return gaps;
}

}  // namespace isa::record::test
