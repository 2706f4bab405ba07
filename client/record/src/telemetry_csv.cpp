#include "isa/record/telemetry_csv.hpp"

namespace isa::record {
namespace {

// One column: the IDL field, its name without the unit suffix, its unit.
#define ISA_COLUMN(field, name, unit)                                                \
  Column {                                                                           \
    name, unit, [](const isa_v2_Telemetry& t, RowBuilder& row) { row.add(t.field); } \
  }

// clang-format off
constexpr Column kColumns[] = {
  ISA_COLUMN(actuator_id, "actuator_id", "id"),
  ISA_COLUMN(sequence_number, "sequence_number", "count"),
  ISA_COLUMN(sample_time_ns, "sample_time", "ns"),
  ISA_COLUMN(plant_time_s, "plant_time", "s"),
  ISA_COLUMN(piston_position_m, "piston_position", "m"),
  ISA_COLUMN(position_sample_count, "position_sample_count", "count"),
  ISA_COLUMN(spool_position_m, "spool_position", "m"),
  ISA_COLUMN(force_N, "force", "N"),
  ISA_COLUMN(supply_pressure_Pa, "supply_pressure", "Pa"),
  ISA_COLUMN(return_pressure_Pa, "return_pressure", "Pa"),
  ISA_COLUMN(chamber_pressure_1_Pa, "chamber_pressure_1", "Pa"),
  ISA_COLUMN(chamber_pressure_2_Pa, "chamber_pressure_2", "Pa"),
  ISA_COLUMN(motor_current_A, "motor_current", "A"),
  ISA_COLUMN(sensor_saturation, "sensor_saturation", "bits"),
  ISA_COLUMN(estimated_position_m, "estimated_position", "m"),
  ISA_COLUMN(estimated_velocity_m_s, "estimated_velocity", "m/s"),
  ISA_COLUMN(estimated_acceleration_m_s2, "estimated_acceleration", "m/s^2"),
  ISA_COLUMN(estimated_mass_ratio, "estimated_mass_ratio", "-"),
  ISA_COLUMN(demand_position_m, "demand_position", "m"),
  ISA_COLUMN(demand_velocity_m_s, "demand_velocity", "m/s"),
  ISA_COLUMN(demand_acceleration_m_s2, "demand_acceleration", "m/s^2"),
  ISA_COLUMN(demand_jerk_m_s3, "demand_jerk", "m/s^3"),
  ISA_COLUMN(controller_kind, "controller_kind", "enum"),
  ISA_COLUMN(spool_command_m, "spool_command", "m"),
  ISA_COLUMN(transfer_offset_m, "transfer_offset", "m"),
  ISA_COLUMN(surface_m_s2, "surface", "m/s^2"),
  ISA_COLUMN(boundary_layer_m_s2, "boundary_layer", "m/s^2"),
  ISA_COLUMN(switching_gain_m_s3, "switching_gain", "m/s^3"),
  ISA_COLUMN(equivalent_control_m_s3, "equivalent_control", "m/s^3"),
  ISA_COLUMN(inversion_region, "inversion_region", "enum"),
  ISA_COLUMN(state, "state", "enum"),
  ISA_COLUMN(active_faults, "active_faults", "bits"),
  ISA_COLUMN(limit_flags, "limit_flags", "bits"),
};
// clang-format on
#undef ISA_COLUMN

}  // namespace

std::span<const Column> columns() {
  return kColumns;
}

std::string header_row() {
  std::string row;
  for (const Column& column : kColumns) {
    if (!row.empty()) row += ',';
    row += column.name;
    row += " [";
    row += column.unit;
    row += ']';
  }
  row += '\n';
  return row;
}

std::string_view format_row(const isa_v2_Telemetry& sample, RowBuilder& row) {
  row.clear();
  for (const Column& column : kColumns) column.append(sample, row);
  return row.finish();
}

}  // namespace isa::record
