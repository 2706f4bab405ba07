// The RT half of an actuator stepped in simulated time (no loop, no DDS): a supply-pressure
// loss while ACTIVE is latched by the RT side itself, which applies the configured safe
// state at once (hold, valve_null or retract), and a reset after the cause is gone starts afresh.
#include <gtest/gtest.h>

#include <cmath>

#include "actuator.hpp"
#include "allocation_counter.hpp"
#include "isa/service/service_config.hpp"
#include "sample_config.hpp"

namespace isa::daemon {
namespace {

std::string sample_config(const std::string& safe_state) {
  return testing::sample_config_text("safe_state: hold", "safe_state: " + safe_state);
}

class ActuatorFault : public ::testing::TestWithParam<const char*> {
 protected:
  ActuatorFault()
      : config_(service::parse_service_config(sample_config(GetParam()), "test", ".")),
        actuator_(config_.actuators.at(0), config_.rt) {}

  // Steps `seconds` of simulated time; the last telemetry sample.
  TelemetrySample run(double seconds) {
    TelemetrySample sample;
    const auto cycles = static_cast<int>(std::lround(seconds / config_.rt.period_s));
    for (int i = 0; i < cycles; ++i) {
      rt::CycleInfo info;
      info.cycle = ++cycle_;
      info.scheduled_ns = static_cast<std::int64_t>(cycle_) * 100'000;
      actuator_.step(info, 0, &sample);
      if (sample.active_faults != 0 && fault_cycle_ == 0) fault_cycle_ = cycle_;
    }
    return sample;
  }
  void mode(service::State state) { actuator_.mode_in.write(ModeCommand{state, ++epoch_, 2.0}); }

  service::ServiceConfig config_;
  Actuator actuator_;
  std::uint64_t cycle_ = 0;
  std::uint64_t epoch_ = 0;
  std::uint64_t fault_cycle_ = 0;
};

TEST_P(ActuatorFault, SupplyLossLatchesTheSafeStateAtOnceAndResetStartsAfresh) {
  const std::string safe_state = GetParam();
  mode(service::State::kDisabled);
  run(0.01);
  mode(service::State::kHold);
  run(0.1);
  mode(service::State::kActive);
  SetpointCommand setpoint;
  setpoint.setpoint.position_m = 0.055;
  setpoint.setpoint.use_generator = true;
  setpoint.arrival_ns = static_cast<std::int64_t>(cycle_) * 100'000;
  setpoint.epoch = epoch_;
  ASSERT_TRUE(actuator_.setpoint_in.try_push(setpoint));
  const TelemetrySample before = run(0.3);
  ASSERT_EQ(before.active_faults, 0u);
  ASSERT_NEAR(before.estimate.position_m, 0.055, 1e-4);

  const std::uint64_t drop_cycle = cycle_;
  actuator_.simulated_plant().set_supply_pressure(20e5);
  const TelemetrySample after = run(0.05);
  ASSERT_NE(after.active_faults & service::bit(service::Fault::kSupplyPressureLoss), 0u);
  // Detected after supply_pressure_loss_time_s (20 ms) of low readings; the reading itself
  // follows the supply through the sensor model, so allow a few ms for it to fall.
  const double detected_after_s = static_cast<double>(fault_cycle_ - drop_cycle) * 1e-4;
  EXPECT_GE(detected_after_s, 0.020);
  EXPECT_LE(detected_after_s, 0.025);
  const double range_m = config_.actuators[0].plant.valve.spool_range_m;
  if (safe_state == "valve_null") {
    EXPECT_EQ(after.spool_command_m, 0.0);
  } else if (safe_state == "retract") {
    EXPECT_NEAR(after.spool_command_m,
                -config_.actuators[0].supervision.retract_spool_fraction * range_m, 1e-12);
  } else {
    // hold: the loop stays closed on the position at the fault (the demand is there).
    EXPECT_NEAR(after.demand.position_m, after.estimate.position_m, 2e-3);
    EXPECT_NE(after.spool_command_m, 0.0);
  }

  // The DDS side confirms FAULT; the cause goes; RESET (FAULT -> DISABLED): valve at null.
  mode(service::State::kFault);
  run(0.01);
  actuator_.simulated_plant().set_supply_pressure(
      config_.actuators[0].plant.fluid.supply_pressure_Pa);
  const TelemetrySample recovered = run(0.05);
  EXPECT_EQ(recovered.active_faults, 0u);
  mode(service::State::kDisabled);
  const TelemetrySample reset = run(0.01);
  EXPECT_EQ(reset.spool_command_m, 0.0);
  EXPECT_EQ(reset.active_faults, 0u);
  mode(service::State::kHold);
  const TelemetrySample holding = run(0.1);
  EXPECT_EQ(holding.active_faults, 0u);
  EXPECT_NEAR(holding.demand.position_m, holding.estimate.position_m, 1e-3);
}

// The whole RT cycle (plant, estimator, demand pipeline, controllers, fault monitor, the
// mailboxes) allocates nothing: HOLD, ACTIVE with timed setpoints, a sweep and a stop, a
// supply fault latched in the safe state, and the telemetry sample every 10th cycle.
TEST_P(ActuatorFault, TheRtCycleAllocatesNothing) {
  mode(service::State::kDisabled);
  run(0.01);
  const control::testing::AllocationCounter counter;
  mode(service::State::kHold);
  run(0.05);
  mode(service::State::kActive);
  for (int i = 0; i < 100; ++i) {
    SetpointCommand setpoint;
    setpoint.setpoint.time_ns = static_cast<std::int64_t>(cycle_) * 100'000;
    setpoint.setpoint.position_m = 0.050 + 1e-5 * i;
    setpoint.arrival_ns = setpoint.setpoint.time_ns;
    setpoint.epoch = epoch_;
    ASSERT_TRUE(actuator_.setpoint_in.try_push(setpoint));
    run(0.001);
  }
  motion::MotionSpec sweep;
  sweep.kind = motion::MotionKind::kSweep;
  sweep.centre_position_m = 0.05;
  sweep.amplitude_m = 0.5e-3;
  sweep.start_frequency_Hz = 20.0;
  sweep.stop_frequency_Hz = 40.0;
  sweep.frequency_count = 2;
  sweep.settle_cycles = 1;
  sweep.measure_cycles = 1;
  ASSERT_TRUE(actuator_.motion_in.try_push(MotionRequest{sweep, 1, epoch_}));
  run(0.4);
  motion::MotionSpec stop;
  ASSERT_TRUE(actuator_.motion_in.try_push(MotionRequest{stop, 2, epoch_}));
  run(0.05);
  actuator_.simulated_plant().set_supply_pressure(20e5);
  run(0.05);
  EXPECT_EQ(counter.allocations(), 0);
  MotionUpdate update;
  int updates = 0;
  while (actuator_.motion_out.try_pop(update)) ++updates;
  EXPECT_GE(updates, 3);  // the sweep's phases and the stop's: the motions did run
  EXPECT_NE(fault_cycle_, 0u);
}

// Raw setpoints (use_generator off, time_ns 0) stream a step: the demand takes it, the piston
// follows.
TEST_P(ActuatorFault, RawSetpointStreamIsFollowed) {
  mode(service::State::kDisabled);
  run(0.01);
  mode(service::State::kHold);
  run(0.05);
  mode(service::State::kActive);
  TelemetrySample last;
  for (int i = 0; i < 200; ++i) {
    SetpointCommand setpoint;
    setpoint.setpoint.position_m = 0.052;
    setpoint.arrival_ns = static_cast<std::int64_t>(cycle_) * 100'000;
    setpoint.epoch = epoch_;
    ASSERT_TRUE(actuator_.setpoint_in.try_push(setpoint));
    last = run(0.001);
  }
  EXPECT_NEAR(last.demand.position_m, 0.052, 1e-9);
  EXPECT_NEAR(last.estimate.position_m, 0.052, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(SafeStates, ActuatorFault,
                         ::testing::Values("hold", "valve_null", "retract"));

}  // namespace
}  // namespace isa::daemon
