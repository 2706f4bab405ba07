// The SMC with the exact inversion of Eq. (35) (SmcTuning::inversion = kExact), closed loop
// on the plant with the Table 4 sensor model (seeded noise), 77 kg: step metrics, the lambda
// limit on both sides, a bumpless switch between the inversions, no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"
#include "closed_loop.hpp"

namespace isa::control {
namespace {

using testing::four_pole_step;
using testing::LoopConfig;

constexpr double kStart = 0.048;
constexpr double kStep = 0.004;
constexpr double kStepTime = 0.01;

testing::StepMetrics step_at(double lambda_hz, GainInversionKind inversion) {
  LoopConfig config;
  config.plant.sensors.noise_enabled = true;
  config.tuning.smc.lambda_rad_s = 2.0 * std::numbers::pi * lambda_hz;
  config.tuning.smc.inversion = inversion;
  config.start_position_m = kStart;
  config.duration_s = sim::kStabilityRunDuration_s;
  config.demand = [](double t) { return four_pole_step(t - kStepTime, kStart, kStep, 100.0); };
  testing::StepMetrics m = testing::step_metrics(run_loop(config), kStart, kStep);
  m.settling_time_s -= kStepTime;
  std::cout << "SMC (" << to_string(inversion) << " inversion) 4 mm step, lambda " << lambda_hz
            << " Hz: rise " << m.rise_time_s * 1e3 << " ms, 2% settling " << m.settling_time_s * 1e3
            << " ms, overshoot " << m.overshoot_pct << " %, p-p over the last 100 ms "
            << m.final_peak_to_peak_m * 1e6 << " um\n";
  return m;
}

TEST(ExactInversionClosedLoop, ShapedStepSettlesFastWithoutOvershootOrLimitCycle) {
  const testing::StepMetrics m = step_at(45.0, GainInversionKind::kExact);
  EXPECT_LE(m.settling_time_s, 0.040);
  EXPECT_LE(m.overshoot_pct, 1.5);
  EXPECT_LT(m.final_peak_to_peak_m, sim::kSustainedOscillation_m);
}

TEST(ExactInversionClosedLoop, StableAtAndBelow50HzAndLimitedByTheValveAt55Hz) {
  // Both sides of the paper's 50-55 Hz limit, with the project's one instability criterion.
  for (const double hz : {40.0, 45.0, 50.0}) {
    EXPECT_FALSE(sim::is_unstable(step_at(hz, GainInversionKind::kExact))) << hz << " Hz";
  }
  EXPECT_TRUE(sim::is_unstable(step_at(55.0, GainInversionKind::kExact)));
}

// Largest period-to-period change of the spool demand in [from_s, to_s].
// A 10 Hz, 3 mm sine (piston at 0.19 m/s at t = 0.2 s, the spool in the dual-gain region,
// where the piecewise model is least accurate), with the inversion `from`, switched to `to`
// at t = 0.2 s unless they are equal.
struct SwitchRun {
  testing::LoopTrace trace;
  GainInversionKind active_at_end;
  double weight_at_end;
};

constexpr double kSwitch_s = 0.2;

SwitchRun track_sine(GainInversionKind from, GainInversionKind to) {
  LoopConfig config;
  config.tuning.smc.inversion = from;
  config.duration_s = 0.4;
  config.demand = [](double t) {
    const double w = 2.0 * std::numbers::pi * 10.0;
    const double a = 3e-3;
    return Demand{0.048 + a * std::sin(w * t), a * w * std::cos(w * t),
                  -a * w * w * std::sin(w * t), -a * w * w * w * std::cos(w * t)};
  };
  SmcTuning retuned;
  retuned.inversion = to;
  SwitchRun run{{}, from, -1.0};
  config.on_period = [&](double t, loop::ClosedLoop& loop) {
    if (std::abs(t - kSwitch_s) < 0.5e-4) {
      loop::ActiveTuning next = config.tuning;
      next.smc = retuned;
      loop.inbox().try_push(testing::tuning_command(config, next));
    }
    run.active_at_end = loop.smc().active_tuning().inversion;
    run.weight_at_end = loop.smc().exact_inversion_weight();
  };
  run.trace = run_loop(config);
  return run;
}

TEST(ExactInversionClosedLoop, SwitchingTheInversionWhileTrackingIsBumpless) {
  // The spool demand must not step at the switch: its largest period-to-period change in the
  // 15 ms after it (before the velocity reverses) stays within what tracking without a switch
  // produces in the same window with either inversion (an unblended switch steps it by
  // 22-25 um in one period there). The blend ends on the new inversion.
  const double from_s = kSwitch_s - 0.001;
  const double to_s = kSwitch_s + 0.015;
  for (const GainInversionKind from : {GainInversionKind::kPiecewise, GainInversionKind::kExact}) {
    const GainInversionKind to = from == GainInversionKind::kExact ? GainInversionKind::kPiecewise
                                                                   : GainInversionKind::kExact;
    const double steady =
        std::max(testing::largest_spool_step(track_sine(from, from).trace, from_s, to_s),
                 testing::largest_spool_step(track_sine(to, to).trace, from_s, to_s));
    const SwitchRun switched = track_sine(from, to);
    const double around = testing::largest_spool_step(switched.trace, from_s, to_s);
    std::cout << to_string(from) << " -> " << to_string(to)
              << ": largest spool step per period after the switch " << around * 1e6
              << " um; without a switch " << steady * 1e6 << " um\n";
    EXPECT_LE(around, 1.5 * steady) << to_string(from) << " -> " << to_string(to);
    EXPECT_EQ(switched.active_at_end, to);
    EXPECT_EQ(switched.weight_at_end, to == GainInversionKind::kExact ? 1.0 : 0.0);
  }
}

TEST(ExactInversionClosedLoop, StepAndBlendAllocateNothing) {
  const NominalModel model(plant::default_plant_params());
  SmcTuning exact;
  exact.inversion = GainInversionKind::kExact;
  SlidingModeController smc(model, exact);
  plant::SensorFrame frame;
  frame.chamber_pressure_1_Pa = 80e5;
  frame.chamber_pressure_2_Pa = 110e5;
  frame.supply_pressure_Pa = 200e5;
  frame.return_pressure_Pa = 1e5;
  smc.set_tuning(SmcTuning{});  // back to piecewise: the blend runs during the loop
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Demand d = testing::four_pole_step(i * 1e-4, 0.048, 0.004, 100.0);
    sink += smc.step(frame, {0.048 + 1e-6 * i, 0.01, 0.1}, d, 1e-4).spool_demand_m;
    if (i == 500) smc.stage_validated_tuning(exact);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
  EXPECT_GT(smc.exact_inversion_weight(), 0.0);
  EXPECT_LT(smc.exact_inversion_weight(), 1.0);
}

}  // namespace
}  // namespace isa::control
