#include "telemetry_message.hpp"

namespace isa::daemon {

isa_v2_Telemetry to_message(const TelemetrySample& sample, std::uint32_t actuator_id) {
  const loop::LoopSample& s = sample.loop;
  isa_v2_Telemetry t{};
  t.actuator_id = actuator_id;
  t.sequence_number = sample.sequence_number;
  t.sample_time_ns = s.time_ns;
  t.plant_time_s = s.frame.time_s;
  t.piston_position_m = s.frame.piston_position_m;
  t.position_sample_count = s.frame.position_sample_count;
  t.spool_position_m = s.frame.spool_position_m;
  t.force_N = s.frame.force_N;
  t.supply_pressure_Pa = s.frame.supply_pressure_Pa;
  t.return_pressure_Pa = s.frame.return_pressure_Pa;
  t.chamber_pressure_1_Pa = s.frame.chamber_pressure_1_Pa;
  t.chamber_pressure_2_Pa = s.frame.chamber_pressure_2_Pa;
  t.motor_current_A = s.frame.motor_current_A;
  t.sensor_saturation = s.frame.saturated;
  t.estimated_position_m = s.estimate.position_m;
  t.estimated_velocity_m_s = s.estimate.velocity_m_s;
  t.estimated_acceleration_m_s2 = s.estimate.acceleration_m_s2;
  t.estimated_mass_ratio = s.mass_ratio;
  t.demand_position_m = s.demand.position_m;
  t.demand_velocity_m_s = s.demand.velocity_m_s;
  t.demand_acceleration_m_s2 = s.demand.acceleration_m_s2;
  t.demand_jerk_m_s3 = s.demand.jerk_m_s3;
  t.controller_kind = static_cast<isa_v2_ControllerKind>(s.controller);
  t.spool_command_m = s.spool_command_m;
  t.transfer_offset_m = s.transfer_offset_m;
  // The SMC's internals are meaningful only while it is the active controller.
  if (s.controller == control::ControllerKind::kSlidingMode) {
    t.surface_m_s2 = s.smc.surface_m_s2;
    t.boundary_layer_m_s2 = s.smc.boundary_layer_m_s2;
    t.switching_gain_m_s3 = s.smc.switching_gain_m_s3;
    t.equivalent_control_m_s3 = s.smc.equivalent_control_m_s3;
    t.inversion_region = static_cast<std::uint8_t>(s.smc.inversion_region);
  }
  t.state = static_cast<isa_v2_ActuatorState>(s.state);
  t.active_faults = s.active_faults;
  t.limit_flags = s.limit_flags;
  return t;
}

}  // namespace isa::daemon
