// Controller selection: bumpless transfer between the SMC and the linear controller while
// holding position against a load, the transfer offset, validation, no allocation.
#include "isa/control/controller_selector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "allocation_counter.hpp"
#include "closed_loop.hpp"

namespace isa::control {
namespace {

constexpr double kHold = 0.048;

struct SwitchResult {
  double largest_step_at_switch_m = 0.0;  // spool demand change per period around the switches
  double largest_step_steady_m = 0.0;     // ... over the 50 ms before the first
  double largest_position_error_m = 0.0;  // |y - y_d| after the first switch
};

// SMC -> linear at 0.15 s and back at 0.3 s, holding 48 mm against 1500 N or tracking a 2 Hz,
// 2 mm sine.
SwitchResult switch_twice(double transfer_time_constant_s, bool tracking) {
  testing::LoopConfig config;
  config.plant.sensors.noise_enabled = true;
  config.tuning.controller = ControllerKind::kSlidingMode;
  config.external_force_N = tracking ? 0.0 : 1500.0;
  config.start_position_m = kHold;
  config.duration_s = 0.45;
  config.selector.transfer_time_constant_s = transfer_time_constant_s;
  if (tracking) {
    config.shaper.linear_filter.pole_frequency_hz = 100.0;
    config.tuning.demand_source = DemandSource::kLinearFilter;
    config.setpoint = [](double t) {
      return kHold + 2e-3 * std::sin(2.0 * std::numbers::pi * 2.0 * t);
    };
  }
  config.on_period = [&config](double t, loop::ClosedLoop& loop) {
    loop::ActiveTuning next = config.tuning;
    const bool switching = std::abs(t - 0.15) < 0.5e-4 || std::abs(t - 0.30) < 0.5e-4;
    if (!switching) return;
    next.controller = t < 0.2 ? ControllerKind::kLinear : ControllerKind::kSlidingMode;
    loop.inbox().try_push(testing::tuning_command(config, next));
  };
  const testing::LoopTrace trace = run_loop(config);
  SwitchResult r;
  const auto& t = trace.time_s;
  const auto& u = trace.spool_demand_m;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double step = std::abs(u[i] - u[i - 1]);
    const bool near_switch = std::abs(t[i] - 0.15) < 1e-3 || std::abs(t[i] - 0.30) < 1e-3;
    if (near_switch) r.largest_step_at_switch_m = std::max(r.largest_step_at_switch_m, step);
    if (t[i] > 0.10 && t[i] < 0.149)
      r.largest_step_steady_m = std::max(r.largest_step_steady_m, step);
    if (t[i] > 0.15) {
      r.largest_position_error_m =
          std::max(r.largest_position_error_m, std::abs(trace.position_m[i] - trace.demand_m[i]));
    }
  }
  return r;
}

TEST(ControllerSelector, SwitchWhileHoldingAgainstALoadIsBumpless) {
  const SwitchResult with = switch_twice(0.02, false);
  const SwitchResult without = switch_twice(1e-4, false);  // offset gone within a period
  std::printf(
      "holding: spool demand step per period %.2f um settled, at the switches %.2f um (%.2f um "
      "without the transfer offset); position error after %.1f um (%.1f um)\n",
      with.largest_step_steady_m * 1e6, with.largest_step_at_switch_m * 1e6,
      without.largest_step_at_switch_m * 1e6, with.largest_position_error_m * 1e6,
      without.largest_position_error_m * 1e6);
  // While holding both laws ask for nearly the same spool (the one that holds the load), so
  // the switch moves the spool demand no more than the hold itself does (noise, estimator),
  // and the position stays within a few encoder counts.
  EXPECT_LE(with.largest_step_at_switch_m, 1.5 * with.largest_step_steady_m);
  EXPECT_LT(with.largest_position_error_m, 10e-6);
}

TEST(ControllerSelector, SwitchWhileTrackingIsBumpless) {
  // In motion the laws disagree (the linear law has no feedforward and a larger error): the
  // offset takes up the difference.
  const SwitchResult with = switch_twice(0.02, true);
  const SwitchResult without = switch_twice(1e-4, true);
  std::printf(
      "tracking: spool demand step per period %.2f um before, at the switches %.2f um (%.2f um "
      "without the transfer offset)\n",
      with.largest_step_steady_m * 1e6, with.largest_step_at_switch_m * 1e6,
      without.largest_step_at_switch_m * 1e6);
  EXPECT_LE(with.largest_step_at_switch_m, 1.5 * with.largest_step_steady_m);
  EXPECT_GT(without.largest_step_at_switch_m, 3.0 * with.largest_step_at_switch_m);
}

TEST(ControllerSelector, TransferOffsetStartsAtTheJumpAndDecays) {
  const NominalModel model(plant::default_plant_params());
  SlidingModeController smc(model, SmcTuning{});
  LinearController linear(model, LinearTuning{});
  ControllerSelector::Params params;
  params.transfer_time_constant_s = 0.01;
  ControllerSelector selector(model, smc, linear, ControllerKind::kSlidingMode, params);
  plant::SensorFrame frame;
  frame.chamber_pressure_1_Pa = 80e5;
  frame.chamber_pressure_2_Pa = 110e5;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  const StateEstimate x{0.05, 0.0, 0.0};
  const Demand d{0.0502, 0.0, 0.0, 0.0};
  double smc_u = 0.0;
  for (int i = 0; i < 10; ++i) smc_u = selector.step(frame, x, d, 1e-4).spool_demand_m;
  EXPECT_EQ(selector.kind(), ControllerKind::kSlidingMode);
  selector.select(ControllerKind::kLinear);
  const ControllerSelector::Output& first = selector.step(frame, x, d, 1e-4);
  EXPECT_EQ(first.kind, ControllerKind::kLinear);
  EXPECT_DOUBLE_EQ(first.spool_demand_m, smc_u);
  const double linear_u = selector.linear_output().spool_demand_m;
  EXPECT_NEAR(first.transfer_offset_m, smc_u - linear_u, 1e-18);
  EXPECT_GT(std::abs(first.transfer_offset_m), 1e-6);  // the controllers do disagree here
  const double offset0 = first.transfer_offset_m;
  for (int i = 0; i < 500; ++i) selector.step(frame, x, d, 1e-4);  // 50 ms = 5 time constants
  EXPECT_NEAR(selector.output().transfer_offset_m, offset0 * std::exp(-5.0),
              1e-9 * std::abs(offset0));
  EXPECT_NEAR(selector.output().spool_demand_m, linear_u + offset0 * std::exp(-5.0), 1e-12);
}

// After reset() (the loop closes afresh) a controller change made while the loop was open
// starts without a transfer offset: the last closed-loop output is history.
TEST(ControllerSelector, ResetStartsTheNextControllerWithoutTransfer) {
  const NominalModel model(plant::default_plant_params());
  SlidingModeController smc(model, SmcTuning{});
  LinearController linear(model, LinearTuning{});
  ControllerSelector selector(model, smc, linear, ControllerKind::kSlidingMode,
                              ControllerSelector::Params{});
  plant::SensorFrame frame;
  frame.chamber_pressure_1_Pa = 80e5;
  frame.chamber_pressure_2_Pa = 110e5;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  const StateEstimate x{0.05, 0.0, 0.0};
  for (int i = 0; i < 10; ++i) selector.step(frame, x, Demand{0.0502, 0.0, 0.0, 0.0}, 1e-4);
  selector.select(ControllerKind::kLinear);
  selector.reset();
  const ControllerSelector::Output& first =
      selector.step(frame, x, Demand{0.05, 0.0, 0.0, 0.0}, 1e-4);
  EXPECT_EQ(first.kind, ControllerKind::kLinear);
  EXPECT_EQ(first.transfer_offset_m, 0.0);
  EXPECT_DOUBLE_EQ(first.spool_demand_m, selector.linear_output().spool_demand_m);
}

TEST(ControllerSelector, RejectionNamesFieldValueAndRange) {
  ControllerSelector::Params p;
  p.transfer_time_constant_s = 0.0;
  try {
    p.validate();
    FAIL() << "accepted a zero time constant";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "transfer_time_constant_s = 0 is outside the allowed range [1e-04, 10]"),
              std::string::npos)
        << e.what();
  }
  const NominalModel model(plant::default_plant_params());
  SlidingModeController smc(model, SmcTuning{});
  LinearController linear(model, LinearTuning{});
  EXPECT_THROW(ControllerSelector(model, smc, linear, ControllerKind::kLinear, p),
               config::ConfigError);
}

TEST(ControllerSelector, StepAndSwitchAllocateNothing) {
  const NominalModel model(plant::default_plant_params());
  SlidingModeController smc(model, SmcTuning{});
  LinearController linear(model, LinearTuning{});
  ControllerSelector selector(model, smc, linear, ControllerKind::kLinear, {});
  plant::SensorFrame frame;
  frame.chamber_pressure_1_Pa = 80e5;
  frame.chamber_pressure_2_Pa = 110e5;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int i = 0; i < 4000; ++i) {
    if (i % 1000 == 500)
      selector.select(i % 2000 == 500 ? ControllerKind::kSlidingMode : ControllerKind::kLinear);
    const Demand d{0.05 + 1e-3 * std::sin(i * 1e-3), 0.0, 0.0, 0.0};
    sink += selector.step(frame, {0.05, 0.001, 0.1}, d, 1e-4).spool_demand_m;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::control
