#include "isa/idl/v1_compat.hpp"

#include <cstddef>
#include <cstring>
#include <type_traits>

namespace isa::idl {
namespace {

// Types whose v2 is field for field the v1 (same names, types and order; enumerations of the
// same numbering) are copied whole. The layout checks fail to compile once v2 changes one of
// them: then it needs a conversion of its own below.
template <class To, class From>
To same_layout_copy(const From& in) {
  static_assert(sizeof(To) == sizeof(From) && std::is_trivially_copyable_v<From>);
  To out;
  std::memcpy(&out, &in, sizeof out);
  return out;
}

#define ISA_SAME_LAYOUT(TYPE, LAST_FIELD)                        \
  static_assert(sizeof(isa_v1_##TYPE) == sizeof(isa_v2_##TYPE)); \
  static_assert(offsetof(isa_v1_##TYPE, LAST_FIELD) == offsetof(isa_v2_##TYPE, LAST_FIELD))
ISA_SAME_LAYOUT(Telemetry, limit_flags);
ISA_SAME_LAYOUT(Setpoint, use_generator);
ISA_SAME_LAYOUT(MotionCommand, measure_cycles);
ISA_SAME_LAYOUT(MotionResult, sweep);
ISA_SAME_LAYOUT(StateCommand, command);
ISA_SAME_LAYOUT(StateCommandResult, reason);
ISA_SAME_LAYOUT(TuningResult, reason);
ISA_SAME_LAYOUT(OwnershipRequest, client_name);
ISA_SAME_LAYOUT(OwnershipStatus, last_reason);
ISA_SAME_LAYOUT(LinearTuning, dual_gain_compensation);
#undef ISA_SAME_LAYOUT

// The copied types carry enumerations and bit sets: v1 numbers them as v2 does (the service's
// C++ numbers are checked against v2's where it converts, in service/daemon/src). Only
// ResultCode (v2 adds REJECTED_CONFLICT) and the fault bits (v2 adds SUSTAINED_OSCILLATION)
// grow, and both only at the end. Bits and sizes are unsigned constants.
#define ISA_SAME_NUMBER(NAME) static_assert(static_cast<int>(isa_v1_##NAME) == isa_v2_##NAME)
ISA_SAME_NUMBER(STATE_INIT);
ISA_SAME_NUMBER(STATE_DISABLED);
ISA_SAME_NUMBER(STATE_HOLD);
ISA_SAME_NUMBER(STATE_ACTIVE);
ISA_SAME_NUMBER(STATE_STOPPING);
ISA_SAME_NUMBER(STATE_FAULT);
ISA_SAME_NUMBER(STATE_COMMAND_ENABLE);
ISA_SAME_NUMBER(STATE_COMMAND_HOLD);
ISA_SAME_NUMBER(STATE_COMMAND_ACTIVATE);
ISA_SAME_NUMBER(STATE_COMMAND_DISABLE);
ISA_SAME_NUMBER(STATE_COMMAND_QUICK_STOP);
ISA_SAME_NUMBER(STATE_COMMAND_RESET);
ISA_SAME_NUMBER(RESULT_ACCEPTED);
ISA_SAME_NUMBER(RESULT_COMPLETED);
ISA_SAME_NUMBER(RESULT_REJECTED_NOT_OWNER);
ISA_SAME_NUMBER(RESULT_REJECTED_STATE);
ISA_SAME_NUMBER(RESULT_REJECTED_INVALID);
ISA_SAME_NUMBER(RESULT_REJECTED_UNKNOWN_ACTUATOR);
ISA_SAME_NUMBER(RESULT_REJECTED_DUPLICATE);
ISA_SAME_NUMBER(RESULT_REJECTED_BUSY);
ISA_SAME_NUMBER(RESULT_ABORTED);
ISA_SAME_NUMBER(MOTION_MOVE_TO);
ISA_SAME_NUMBER(MOTION_STEP);
ISA_SAME_NUMBER(MOTION_SINE);
ISA_SAME_NUMBER(MOTION_SWEEP);
ISA_SAME_NUMBER(MOTION_STOP);
ISA_SAME_NUMBER(CONTROLLER_SLIDING_MODE);
ISA_SAME_NUMBER(CONTROLLER_LINEAR);
ISA_SAME_NUMBER(DEMAND_RAW);
ISA_SAME_NUMBER(DEMAND_LINEAR_FILTER);
ISA_SAME_NUMBER(DEMAND_CONSTRAINED_TRAJECTORY);
ISA_SAME_NUMBER(BACKEND_SIMULATED);
ISA_SAME_NUMBER(BACKEND_HARDWARE);
ISA_SAME_NUMBER(OWNERSHIP_CLAIM);
ISA_SAME_NUMBER(OWNERSHIP_RELEASE);
#undef ISA_SAME_NUMBER

#define ISA_SAME_CONSTANT(NAME) static_assert(isa_v1_##NAME == isa_v2_##NAME)
ISA_SAME_CONSTANT(FAULT_FOLLOWING_ERROR);
ISA_SAME_CONSTANT(FAULT_SUPPLY_PRESSURE_LOSS);
ISA_SAME_CONSTANT(FAULT_POSITION_SENSOR);
ISA_SAME_CONSTANT(FAULT_SPOOL_SENSOR);
ISA_SAME_CONSTANT(FAULT_FORCE_SENSOR);
ISA_SAME_CONSTANT(FAULT_PRESSURE_SENSOR);
ISA_SAME_CONSTANT(FAULT_HARD_STROKE_LIMIT);
ISA_SAME_CONSTANT(FAULT_ESTIMATOR_DIVERGED);
ISA_SAME_CONSTANT(FAULT_CONTROLLER_OUTPUT);
ISA_SAME_CONSTANT(FAULT_BACKEND_LINK);
ISA_SAME_CONSTANT(FAULT_RT_OVERRUN);
ISA_SAME_CONSTANT(LIMIT_SPOOL_SATURATED);
ISA_SAME_CONSTANT(LIMIT_SOFT_STROKE);
ISA_SAME_CONSTANT(LIMIT_SETPOINT_STALE);
ISA_SAME_CONSTANT(SATURATED_POSITION);
ISA_SAME_CONSTANT(SATURATED_SPOOL);
ISA_SAME_CONSTANT(SATURATED_FORCE);
ISA_SAME_CONSTANT(SATURATED_SUPPLY_PRESSURE);
ISA_SAME_CONSTANT(SATURATED_RETURN_PRESSURE);
ISA_SAME_CONSTANT(SATURATED_CHAMBER_PRESSURE_1);
ISA_SAME_CONSTANT(SATURATED_CHAMBER_PRESSURE_2);
ISA_SAME_CONSTANT(SATURATED_MOTOR_CURRENT);
ISA_SAME_CONSTANT(MAX_SWEEP_POINTS);
#undef ISA_SAME_CONSTANT

template <class To, class From>
void copy_text(To& out, const From& in) {
  static_assert(sizeof out == sizeof in);
  std::memcpy(out, in, sizeof out);
}

isa_v1_SmcTuning to_v1(const isa_v2_SmcTuning& in) {
  return {in.lambda_rad_s, in.eta_m_s3, in.gain_bound, in.g_factor};
}

isa_v2_SmcTuning to_v2(const isa_v1_SmcTuning& in, isa_v2_GainInversion inversion) {
  return {in.lambda_rad_s, in.eta_m_s3, in.gain_bound, in.g_factor, inversion};
}

isa_v1_LoopStatistics to_v1(const isa_v2_LoopStatistics& in) {
  return {in.period_ns,
          in.cycles,
          in.wakeup_latency_p50_ns,
          in.wakeup_latency_p99_ns,
          in.wakeup_latency_max_ns,
          in.execution_time_p50_ns,
          in.execution_time_p99_ns,
          in.execution_time_max_ns,
          in.late_cycles,
          in.telemetry_drops};
}

}  // namespace

isa_v1_ResultCode to_v1(isa_v2_ResultCode code) {
  // v1 has no conflict code: "not allowed in the current state" is the closest.
  if (code == isa_v2_RESULT_REJECTED_CONFLICT) return isa_v1_RESULT_REJECTED_STATE;
  return static_cast<isa_v1_ResultCode>(code);
}

isa_v1_Telemetry to_v1(const isa_v2_Telemetry& in) {
  return same_layout_copy<isa_v1_Telemetry>(in);
}

isa_v1_Status to_v1(const isa_v2_Status& in) {
  isa_v1_Status out{};
  out.actuator_id = in.actuator_id;
  copy_text(out.actuator_name, in.actuator_name);
  out.time_ns = in.time_ns;
  out.state = static_cast<isa_v1_ActuatorState>(in.state);
  out.previous_state = static_cast<isa_v1_ActuatorState>(in.previous_state);
  out.transition_time_ns = in.transition_time_ns;
  copy_text(out.transition_reason, in.transition_reason);
  // Fault bits v2 added (FAULT_SUSTAINED_OSCILLATION) are passed on: v1's own rule for its
  // bit sets is "stable numbers, only add", so a v1 reader ignores a bit it does not know.
  out.active_faults = in.active_faults;
  out.latched_faults = in.latched_faults;
  out.rejected_setpoints = in.rejected_setpoints;
  out.last_rejected_setpoint_client_id = in.last_rejected_setpoint_client_id;
  copy_text(out.last_setpoint_rejection, in.last_setpoint_rejection);
  out.owner_client_id = in.owner_client_id;
  copy_text(out.owner_name, in.owner_name);
  out.controller_kind = static_cast<isa_v1_ControllerKind>(in.controller_kind);
  out.demand_source = static_cast<isa_v1_DemandSource>(in.demand_source);
  out.smc = to_v1(in.smc);
  out.linear = same_layout_copy<isa_v1_LinearTuning>(in.linear);
  out.backend = static_cast<isa_v1_BackendKind>(in.backend);
  out.loop = to_v1(in.loop);
  copy_text(out.service_version, in.service_version);
  copy_text(out.git_revision, in.git_revision);
  copy_text(out.plant_parameter_file, in.plant_parameter_file);
  return out;
}

isa_v1_OwnershipStatus to_v1(const isa_v2_OwnershipStatus& in) {
  isa_v1_OwnershipStatus out = same_layout_copy<isa_v1_OwnershipStatus>(in);
  out.last_code = to_v1(in.last_code);
  return out;
}

isa_v1_StateCommandResult to_v1(const isa_v2_StateCommandResult& in) {
  isa_v1_StateCommandResult out = same_layout_copy<isa_v1_StateCommandResult>(in);
  out.code = to_v1(in.code);
  return out;
}

isa_v1_TuningResult to_v1(const isa_v2_TuningResult& in) {
  isa_v1_TuningResult out = same_layout_copy<isa_v1_TuningResult>(in);
  out.code = to_v1(in.code);
  return out;
}

isa_v1_MotionResult to_v1(const isa_v2_MotionResult& in) {
  static_assert(sizeof(isa_v1_SweepPoint) == sizeof(isa_v2_SweepPoint));
  isa_v1_MotionResult out = same_layout_copy<isa_v1_MotionResult>(in);
  out.code = to_v1(in.code);
  out.sweep._release = false;  // borrowed from `in`
  return out;
}

isa_v2_Setpoint to_v2(const isa_v1_Setpoint& in) {
  return same_layout_copy<isa_v2_Setpoint>(in);
}

isa_v2_MotionCommand to_v2(const isa_v1_MotionCommand& in) {
  return same_layout_copy<isa_v2_MotionCommand>(in);
}

isa_v2_StateCommand to_v2(const isa_v1_StateCommand& in) {
  return same_layout_copy<isa_v2_StateCommand>(in);
}

isa_v2_OwnershipRequest to_v2(const isa_v1_OwnershipRequest& in) {
  return same_layout_copy<isa_v2_OwnershipRequest>(in);
}

isa_v2_TuningRequest to_v2(const isa_v1_TuningRequest& in, isa_v2_GainInversion inversion) {
  isa_v2_TuningRequest out{};
  out.actuator_id = in.actuator_id;
  out.client_id = in.client_id;
  out.request_id = in.request_id;
  out.controller_kind = static_cast<isa_v2_ControllerKind>(in.controller_kind);
  out.demand_source = static_cast<isa_v2_DemandSource>(in.demand_source);
  out.has_smc = in.has_smc;
  out.smc = to_v2(in.smc, inversion);
  out.has_linear = in.has_linear;
  out.linear = same_layout_copy<isa_v2_LinearTuning>(in.linear);
  out.allow_beyond_lambda_max = false;  // v1 cannot ask for it
  return out;
}

}  // namespace isa::idl
