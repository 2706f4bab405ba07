// The closed loop stepped in simulated time (no threads, no DDS): a supply-pressure loss
// while ACTIVE is latched by the loop itself, which applies the configured safe state at
// once (hold, valve_null or retract), and a reset after the cause is gone starts afresh; the
// whole cycle allocates nothing.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "loop_fixture.hpp"

namespace isa::loop {
namespace {

class ClosedLoopFault : public ::testing::TestWithParam<const char*> {
 protected:
  ClosedLoopFault() : fx_("safe_state: hold", std::string("safe_state: ") + GetParam()) {}

  void setpoint(double position_m, std::int64_t time_ns = 0, bool use_generator = false) {
    SetpointCommand command;
    command.setpoint.time_ns = time_ns;
    command.setpoint.position_m = position_m;
    command.setpoint.use_generator = use_generator;
    command.arrival_ns = fx_.now_ns();
    fx_.send(command);
  }

  testing::LoopFixture fx_;
};

TEST_P(ClosedLoopFault, SupplyLossLatchesTheSafeStateAtOnceAndResetStartsAfresh) {
  const std::string safe_state = GetParam();
  fx_.mode(service::State::kDisabled);
  fx_.run(0.01);
  fx_.mode(service::State::kHold);
  fx_.run(0.1);
  fx_.mode(service::State::kActive);
  setpoint(0.055, 0, true);
  const LoopSample before = fx_.run(0.3);
  ASSERT_EQ(before.active_faults, 0u);
  ASSERT_NEAR(before.estimate.position_m, 0.055, 1e-4);

  const std::uint64_t drop_cycle = fx_.cycle();
  fx_.plant().set_supply_pressure(20e5);
  const LoopSample after = fx_.run(0.05);
  ASSERT_NE(after.active_faults & service::bit(service::Fault::kSupplyPressureLoss), 0u);
  EXPECT_TRUE(fx_.loop().fault_latched());
  // Detected after supply_pressure_loss_time_s (20 ms) of low readings; the reading itself
  // follows the supply through the sensor model, so allow a few ms for it to fall.
  const double detected_after_s = static_cast<double>(fx_.first_fault_cycle() - drop_cycle) * 1e-4;
  EXPECT_GE(detected_after_s, 0.020);
  EXPECT_LE(detected_after_s, 0.025);
  const double range_m = fx_.actuator().plant.valve.spool_range_m;
  if (safe_state == "valve_null") {
    EXPECT_EQ(after.spool_command_m, 0.0);
  } else if (safe_state == "retract") {
    EXPECT_NEAR(after.spool_command_m, -fx_.actuator().supervision.retract_spool_fraction * range_m,
                1e-12);
  } else {
    // hold: the loop stays closed on the position at the fault (the demand is there).
    EXPECT_NEAR(after.demand.position_m, after.estimate.position_m, 2e-3);
    EXPECT_NE(after.spool_command_m, 0.0);
  }

  // The non-RT side confirms FAULT; the cause goes; RESET (FAULT -> DISABLED): valve at null.
  fx_.mode(service::State::kFault);
  fx_.run(0.01);
  fx_.plant().set_supply_pressure(fx_.actuator().plant.fluid.supply_pressure_Pa);
  const LoopSample recovered = fx_.run(0.05);
  EXPECT_EQ(recovered.active_faults, 0u);
  fx_.mode(service::State::kDisabled);
  const LoopSample reset = fx_.run(0.01);
  EXPECT_EQ(reset.spool_command_m, 0.0);
  EXPECT_EQ(reset.active_faults, 0u);
  EXPECT_FALSE(fx_.loop().fault_latched());
  fx_.mode(service::State::kHold);
  const LoopSample holding = fx_.run(0.1);
  EXPECT_EQ(holding.active_faults, 0u);
  EXPECT_NEAR(holding.demand.position_m, holding.estimate.position_m, 1e-3);
  EXPECT_TRUE(fx_.all_pushed());
}

// The whole cycle (backend read and write, estimator, demand pipeline, controllers, fault
// monitor, the inbox) allocates nothing: HOLD, ACTIVE with timed setpoints, a sweep and a
// stop, a supply fault latched in the safe state.
TEST_P(ClosedLoopFault, TheCycleAllocatesNothing) {
  fx_.mode(service::State::kDisabled);
  fx_.run(0.01);
  const control::testing::AllocationCounter counter;
  fx_.mode(service::State::kHold);
  fx_.run(0.05);
  fx_.mode(service::State::kActive);
  for (int i = 0; i < 100; ++i) {
    setpoint(0.050 + 1e-5 * i, fx_.now_ns());
    fx_.run(0.001);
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
  fx_.send(MotionCommand{sweep, 1});
  int events = 0;
  for (int i = 0; i < 4000; ++i) {
    fx_.step();
    events += static_cast<int>(fx_.loop().motion_events().size());
  }
  fx_.send(MotionCommand{motion::MotionSpec{}, 2});  // STOP
  for (int i = 0; i < 500; ++i) {
    fx_.step();
    events += static_cast<int>(fx_.loop().motion_events().size());
  }
  fx_.plant().set_supply_pressure(20e5);
  fx_.run(0.05);
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_GE(events, 3);  // the sweep's phases and the stop's: the motions did run
  EXPECT_NE(fx_.first_fault_cycle(), 0u);
  EXPECT_TRUE(fx_.all_pushed());
}

// Raw setpoints (use_generator off, time_ns 0) stream a step: the demand takes it, the piston
// follows.
TEST_P(ClosedLoopFault, RawSetpointStreamIsFollowed) {
  fx_.activate();
  LoopSample last;
  for (int i = 0; i < 200; ++i) {
    setpoint(0.052);
    last = fx_.run(0.001);
  }
  EXPECT_NEAR(last.demand.position_m, 0.052, 1e-9);
  EXPECT_NEAR(last.estimate.position_m, 0.052, 1e-4);
  EXPECT_EQ(fx_.loop().refused_setpoints(), 0u);
}

INSTANTIATE_TEST_SUITE_P(SafeStates, ClosedLoopFault,
                         ::testing::Values("hold", "valve_null", "retract"));

}  // namespace
}  // namespace isa::loop
