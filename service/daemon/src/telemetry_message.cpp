#include "telemetry_message.hpp"

#include "isa/plant/sensor_frame.hpp"
#include "isa/service/fault.hpp"
#include "isa/service/state_machine.hpp"

namespace isa::daemon {

// The message carries the state by static_cast and the fault, limit and sensor-saturation sets
// as they are: the IDL's numbers must be the C++ ones (a change on one side fails to compile).
// v1's numbers are checked against v2's in idl/src/v1_compat.cpp.
using service::bit;
using service::Fault;
using service::LimitFlag;
using service::State;

static_assert(static_cast<int>(State::kInit) == isa_v2_STATE_INIT);
static_assert(static_cast<int>(State::kDisabled) == isa_v2_STATE_DISABLED);
static_assert(static_cast<int>(State::kHold) == isa_v2_STATE_HOLD);
static_assert(static_cast<int>(State::kActive) == isa_v2_STATE_ACTIVE);
static_assert(static_cast<int>(State::kStopping) == isa_v2_STATE_STOPPING);
static_assert(static_cast<int>(State::kFault) == isa_v2_STATE_FAULT);
static_assert(service::kStateCount == isa_v2_STATE_FAULT + 1);

static_assert(bit(Fault::kFollowingError) == isa_v2_FAULT_FOLLOWING_ERROR);
static_assert(bit(Fault::kSupplyPressureLoss) == isa_v2_FAULT_SUPPLY_PRESSURE_LOSS);
static_assert(bit(Fault::kPositionSensor) == isa_v2_FAULT_POSITION_SENSOR);
static_assert(bit(Fault::kSpoolSensor) == isa_v2_FAULT_SPOOL_SENSOR);
static_assert(bit(Fault::kForceSensor) == isa_v2_FAULT_FORCE_SENSOR);
static_assert(bit(Fault::kPressureSensor) == isa_v2_FAULT_PRESSURE_SENSOR);
static_assert(bit(Fault::kHardStrokeLimit) == isa_v2_FAULT_HARD_STROKE_LIMIT);
static_assert(bit(Fault::kEstimatorDiverged) == isa_v2_FAULT_ESTIMATOR_DIVERGED);
static_assert(bit(Fault::kControllerOutput) == isa_v2_FAULT_CONTROLLER_OUTPUT);
static_assert(bit(Fault::kBackendLink) == isa_v2_FAULT_BACKEND_LINK);
static_assert(bit(Fault::kRtOverrun) == isa_v2_FAULT_RT_OVERRUN);
static_assert(bit(Fault::kSustainedOscillation) == isa_v2_FAULT_SUSTAINED_OSCILLATION);
static_assert(service::kAllFaults == (isa_v2_FAULT_SUSTAINED_OSCILLATION << 1) - 1);

static_assert(bit(LimitFlag::kSpoolSaturated) == isa_v2_LIMIT_SPOOL_SATURATED);
static_assert(bit(LimitFlag::kSoftStroke) == isa_v2_LIMIT_SOFT_STROKE);
static_assert(bit(LimitFlag::kSetpointStale) == isa_v2_LIMIT_SETPOINT_STALE);

static_assert(plant::kSaturatedPosition == isa_v2_SATURATED_POSITION);
static_assert(plant::kSaturatedSpool == isa_v2_SATURATED_SPOOL);
static_assert(plant::kSaturatedForce == isa_v2_SATURATED_FORCE);
static_assert(plant::kSaturatedSupplyPressure == isa_v2_SATURATED_SUPPLY_PRESSURE);
static_assert(plant::kSaturatedReturnPressure == isa_v2_SATURATED_RETURN_PRESSURE);
static_assert(plant::kSaturatedChamberPressure1 == isa_v2_SATURATED_CHAMBER_PRESSURE_1);
static_assert(plant::kSaturatedChamberPressure2 == isa_v2_SATURATED_CHAMBER_PRESSURE_2);
static_assert(plant::kSaturatedMotorCurrent == isa_v2_SATURATED_MOTOR_CURRENT);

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
  t.controller_kind = static_cast<isa_v2_ControllerKind>(s.controller);  // checked in tuning.cpp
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
