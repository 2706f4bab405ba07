// The IDL's enumerations and bit constants mirror the C++ ones with the same numbers: the
// service converts between them by static_cast. A change on one side only fails to compile.
#include <gtest/gtest.h>

#include "isa/control/controller_selector.hpp"
#include "isa/control/demand_shaper.hpp"
#include "isa/idl/types.hpp"
#include "isa/plant/sensor_frame.hpp"
#include "isa/service/fault.hpp"
#include "isa/service/state_machine.hpp"

namespace isa {
namespace {

using service::bit;
using service::Command;
using service::Fault;
using service::LimitFlag;
using service::State;

template <class A, class B>
constexpr bool same(A a, B b) {
  return static_cast<long long>(a) == static_cast<long long>(b);
}

// isa::v1 (frozen)
static_assert(same(State::kInit, isa_v1_STATE_INIT));
static_assert(same(State::kDisabled, isa_v1_STATE_DISABLED));
static_assert(same(State::kHold, isa_v1_STATE_HOLD));
static_assert(same(State::kActive, isa_v1_STATE_ACTIVE));
static_assert(same(State::kStopping, isa_v1_STATE_STOPPING));
static_assert(same(State::kFault, isa_v1_STATE_FAULT));
static_assert(service::kStateCount == isa_v1_STATE_FAULT + 1);

static_assert(same(Command::kEnable, isa_v1_STATE_COMMAND_ENABLE));
static_assert(same(Command::kHold, isa_v1_STATE_COMMAND_HOLD));
static_assert(same(Command::kActivate, isa_v1_STATE_COMMAND_ACTIVATE));
static_assert(same(Command::kDisable, isa_v1_STATE_COMMAND_DISABLE));
static_assert(same(Command::kQuickStop, isa_v1_STATE_COMMAND_QUICK_STOP));
static_assert(same(Command::kReset, isa_v1_STATE_COMMAND_RESET));
static_assert(service::kCommandCount == isa_v1_STATE_COMMAND_RESET + 1);

static_assert(bit(Fault::kFollowingError) == isa_v1_FAULT_FOLLOWING_ERROR);
static_assert(bit(Fault::kSupplyPressureLoss) == isa_v1_FAULT_SUPPLY_PRESSURE_LOSS);
static_assert(bit(Fault::kPositionSensor) == isa_v1_FAULT_POSITION_SENSOR);
static_assert(bit(Fault::kSpoolSensor) == isa_v1_FAULT_SPOOL_SENSOR);
static_assert(bit(Fault::kForceSensor) == isa_v1_FAULT_FORCE_SENSOR);
static_assert(bit(Fault::kPressureSensor) == isa_v1_FAULT_PRESSURE_SENSOR);
static_assert(bit(Fault::kHardStrokeLimit) == isa_v1_FAULT_HARD_STROKE_LIMIT);
static_assert(bit(Fault::kEstimatorDiverged) == isa_v1_FAULT_ESTIMATOR_DIVERGED);
static_assert(bit(Fault::kControllerOutput) == isa_v1_FAULT_CONTROLLER_OUTPUT);
static_assert(bit(Fault::kBackendLink) == isa_v1_FAULT_BACKEND_LINK);
static_assert(bit(Fault::kRtOverrun) == isa_v1_FAULT_RT_OVERRUN);
// v1 has no bit beyond rt_overrun; every v1 bit is a service fault of the same value.
static_assert((service::kAllFaults & ((isa_v1_FAULT_RT_OVERRUN << 1) - 1)) ==
              (isa_v1_FAULT_RT_OVERRUN << 1) - 1);

static_assert(bit(LimitFlag::kSpoolSaturated) == isa_v1_LIMIT_SPOOL_SATURATED);
static_assert(bit(LimitFlag::kSoftStroke) == isa_v1_LIMIT_SOFT_STROKE);
static_assert(bit(LimitFlag::kSetpointStale) == isa_v1_LIMIT_SETPOINT_STALE);

static_assert(plant::kSaturatedPosition == isa_v1_SATURATED_POSITION);
static_assert(plant::kSaturatedSpool == isa_v1_SATURATED_SPOOL);
static_assert(plant::kSaturatedForce == isa_v1_SATURATED_FORCE);
static_assert(plant::kSaturatedSupplyPressure == isa_v1_SATURATED_SUPPLY_PRESSURE);
static_assert(plant::kSaturatedReturnPressure == isa_v1_SATURATED_RETURN_PRESSURE);
static_assert(plant::kSaturatedChamberPressure1 == isa_v1_SATURATED_CHAMBER_PRESSURE_1);
static_assert(plant::kSaturatedChamberPressure2 == isa_v1_SATURATED_CHAMBER_PRESSURE_2);
static_assert(plant::kSaturatedMotorCurrent == isa_v1_SATURATED_MOTOR_CURRENT);

static_assert(same(control::ControllerKind::kSlidingMode, isa_v1_CONTROLLER_SLIDING_MODE));
static_assert(same(control::ControllerKind::kLinear, isa_v1_CONTROLLER_LINEAR));
static_assert(same(control::DemandSource::kRaw, isa_v1_DEMAND_RAW));
static_assert(same(control::DemandSource::kLinearFilter, isa_v1_DEMAND_LINEAR_FILTER));
static_assert(same(control::DemandSource::kConstrainedTrajectory,
                   isa_v1_DEMAND_CONSTRAINED_TRAJECTORY));

// isa::v2 (development)
static_assert(same(State::kInit, isa_v2_STATE_INIT));
static_assert(same(State::kDisabled, isa_v2_STATE_DISABLED));
static_assert(same(State::kHold, isa_v2_STATE_HOLD));
static_assert(same(State::kActive, isa_v2_STATE_ACTIVE));
static_assert(same(State::kStopping, isa_v2_STATE_STOPPING));
static_assert(same(State::kFault, isa_v2_STATE_FAULT));
static_assert(service::kStateCount == isa_v2_STATE_FAULT + 1);

static_assert(same(Command::kEnable, isa_v2_STATE_COMMAND_ENABLE));
static_assert(same(Command::kHold, isa_v2_STATE_COMMAND_HOLD));
static_assert(same(Command::kActivate, isa_v2_STATE_COMMAND_ACTIVATE));
static_assert(same(Command::kDisable, isa_v2_STATE_COMMAND_DISABLE));
static_assert(same(Command::kQuickStop, isa_v2_STATE_COMMAND_QUICK_STOP));
static_assert(same(Command::kReset, isa_v2_STATE_COMMAND_RESET));
static_assert(service::kCommandCount == isa_v2_STATE_COMMAND_RESET + 1);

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

static_assert(same(control::ControllerKind::kSlidingMode, isa_v2_CONTROLLER_SLIDING_MODE));
static_assert(same(control::ControllerKind::kLinear, isa_v2_CONTROLLER_LINEAR));
static_assert(same(control::DemandSource::kRaw, isa_v2_DEMAND_RAW));
static_assert(same(control::DemandSource::kLinearFilter, isa_v2_DEMAND_LINEAR_FILTER));
static_assert(same(control::DemandSource::kConstrainedTrajectory,
                   isa_v2_DEMAND_CONSTRAINED_TRAJECTORY));

TEST(IdlMirror, EnumerationsAndBitsAgreeAtCompileTime) {
  SUCCEED();
}

}  // namespace
}  // namespace isa
