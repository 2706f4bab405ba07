// The SMC with the state estimator, closed loop on the plant with the Table 4 sensor model
// (seeded noise), 77 kg: the paper's Sec. 4.1 tuning claims.
#include <gtest/gtest.h>

#include <numbers>

#include "closed_loop.hpp"

namespace isa::control {
namespace {

using testing::four_pole_step;
using testing::LoopConfig;
using testing::run_loop;
using testing::step_metrics;

constexpr double kStart = 0.048;
constexpr double kStep = 0.004;
constexpr double kStepTime = 0.01;

testing::StepMetrics step_at(double lambda_hz) {
  LoopConfig config;
  config.plant.sensors.noise_enabled = true;
  config.tuning.smc.lambda_rad_s = 2.0 * std::numbers::pi * lambda_hz;
  config.start_position_m = kStart;
  config.duration_s = sim::kStabilityRunDuration_s;
  config.demand = [](double t) { return four_pole_step(t - kStepTime, kStart, kStep, 100.0); };
  testing::StepMetrics m = step_metrics(run_loop(config), kStart, kStep);
  m.settling_time_s -= kStepTime;
  std::cout << "SMC 4 mm step, 77 kg, lambda " << lambda_hz << " Hz: rise " << m.rise_time_s * 1e3
            << " ms, 2% settling " << m.settling_time_s * 1e3 << " ms, overshoot "
            << m.overshoot_pct << " %, p-p over the last 100 ms " << m.final_peak_to_peak_m * 1e6
            << " um\n";
  return m;
}

TEST(SlidingModeClosedLoop, ShapedStepSettlesFastWithoutOvershootOrLimitCycle) {
  const testing::StepMetrics m = step_at(45.0);
  EXPECT_LE(m.settling_time_s, 0.045);
  EXPECT_LE(m.overshoot_pct, 3.0);
  EXPECT_LT(m.final_peak_to_peak_m, sim::kSustainedOscillation_m);
}

TEST(SlidingModeClosedLoop, SettlingShrinksAsLambdaRisesTo45Hz) {
  const double settle_30 = step_at(30.0).settling_time_s;
  const double settle_38 = step_at(38.0).settling_time_s;
  const double settle_45 = step_at(45.0).settling_time_s;
  EXPECT_GT(settle_30, settle_38);
  EXPECT_GT(settle_38, settle_45);
}

// The paper's Sec. 4.1 claim, both sides: performance deteriorates between lambda = 50 and
// 55 Hz "to the point where it was on the limit of stability". With the project's one
// instability criterion (isa::sim::is_unstable: a sustained or growing oscillation, not a
// decay): stable at and below the lower bound, unstable above the upper one. The valve
// (200 Hz, zeta 0.7, its assumed 0.2 ms delay; plant/config/isa-plant.yaml) sets the limit
// with the paper's piecewise inversion (54.5 Hz in the study).
TEST(SlidingModeClosedLoop, StableAtAndBelow50HzUnstableAbove55Hz) {
  for (double hz : {40.0, 45.0, 50.0}) {
    EXPECT_FALSE(sim::is_unstable(step_at(hz))) << "lambda " << hz << " Hz";
  }
  for (double hz : {56.0, 60.0, 70.0}) {
    EXPECT_TRUE(sim::is_unstable(step_at(hz))) << "lambda " << hz << " Hz";
  }
}

}  // namespace
}  // namespace isa::control
