// A sweep in closed loop on the simulated plant (Table 4 sensors) with the state estimator
// and the SMC, through the demand pipeline exactly as the service runs it: HOLD, ACTIVE, a
// SWEEP measured against the estimated position (what the service uses), and once more
// against the plant's true position for comparison. The result should look like the study's
// 1 mm frequency response: unity gain at low frequency and a -3 dB bandwidth near the
// force-limited ceiling (README: 55.9 Hz with ideal sensors against the true position).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/motion/demand_pipeline.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::motion {
namespace {

// What the sweep measures the demand against.
enum class Measured { kEstimate, kTruePosition };

struct SweepResult {
  std::vector<SweepPoint> points;
  double bandwidth_Hz = 0.0;  // -3 dB, interpolated in log frequency
};

SweepResult closed_loop_sweep(Measured measured) {
  const plant::PlantParams params = plant::default_plant_params();
  plant::SimulatedPlant plant(params, 0.05);
  const control::NominalModel model(params);
  control::StateEstimator estimator(model, control::StateEstimator::Params{});
  control::SlidingModeController smc(model, control::SmcTuning{});
  DemandPipeline pipeline(model, {});
  const double dt = plant.control_period_s();
  const auto period_ns = static_cast<std::int64_t>(std::llround(dt * 1e9));

  MotionSpec sweep;
  sweep.kind = MotionKind::kSweep;
  sweep.centre_position_m = 0.05;
  sweep.amplitude_m = 0.001;
  sweep.start_frequency_Hz = 4.0;
  sweep.stop_frequency_Hz = 70.0;
  sweep.frequency_count = 14;
  sweep.settle_cycles = 5;
  sweep.measure_cycles = 5;
  EXPECT_FALSE(validate(sweep, MotionBounds{}));

  std::int64_t now = 0;
  PipelineMode mode = PipelineMode::kOpenLoop;
  for (long k = 0; k < 200'000 && pipeline.motion().phase() != MotionPhase::kCompleted; ++k) {
    const plant::SensorFrame frame = plant.sensor_frame();
    const control::StateEstimate estimate = estimator.step(frame, dt);
    // 10 ms open loop (the estimator settles), HOLD for 0.1 s, then ACTIVE and the sweep.
    if (k == 100 || k == 1100) {
      mode = k == 100 ? PipelineMode::kHold : PipelineMode::kActive;
      pipeline.enter(mode, estimate.position_m, 0.0);
      if (k == 1100) {
        EXPECT_TRUE(pipeline.start_motion(sweep, 1));
      }
    }
    const double position_m = measured == Measured::kEstimate
                                  ? estimate.position_m
                                  : plant.state()[plant::kPistonPosition];
    const DemandPipeline::Output& out = pipeline.step(now, dt, frame, position_m);
    if (mode == PipelineMode::kOpenLoop) {
      smc.reset(out.demand);
      plant.apply_valve_command(0.0);
    } else {
      plant.apply_valve_command(smc.step(frame, estimate, out.demand, dt).spool_demand_m);
    }
    plant.advance();
    now += period_ns;
  }
  EXPECT_EQ(pipeline.motion().phase(), MotionPhase::kCompleted);
  SweepResult result;
  result.points.assign(pipeline.motion().sweep_points().begin(),
                       pipeline.motion().sweep_points().end());
  const double half_power = 1.0 / std::sqrt(2.0);
  for (std::size_t k = 1; k < result.points.size() && result.bandwidth_Hz == 0.0; ++k) {
    const SweepPoint& a = result.points[k - 1];
    const SweepPoint& b = result.points[k];
    if (b.gain < half_power) {
      const double f = (a.gain - half_power) / (a.gain - b.gain);
      result.bandwidth_Hz = a.frequency_Hz * std::pow(b.frequency_Hz / a.frequency_Hz, f);
    }
  }
  return result;
}

TEST(ClosedLoopSweep, SmcOnThePlantHasASensibleBandwidth) {
  const SweepResult estimate = closed_loop_sweep(Measured::kEstimate);
  const SweepResult truth = closed_loop_sweep(Measured::kTruePosition);
  ASSERT_EQ(estimate.points.size(), 14u);
  ASSERT_EQ(truth.points.size(), 14u);
  std::printf("frequency   estimate: gain  phase     true position: gain  phase\n");
  for (std::size_t k = 0; k < estimate.points.size(); ++k) {
    const SweepPoint& e = estimate.points[k];
    const SweepPoint& t = truth.points[k];
    std::printf("%7.2f Hz            %.3f %7.1f deg                %.3f %7.1f deg\n",
                e.frequency_Hz, e.gain, e.phase_rad * 180 / std::numbers::pi, t.gain,
                t.phase_rad * 180 / std::numbers::pi);
  }
  std::printf("-3 dB bandwidth: %.1f Hz (estimate), %.1f Hz (true position)\n",
              estimate.bandwidth_Hz, truth.bandwidth_Hz);
  for (const SweepResult* r : {&estimate, &truth}) {
    EXPECT_NEAR(r->points[0].gain, 1.0, 0.02);
    EXPECT_GT(r->points[0].phase_rad, -5.0 * std::numbers::pi / 180);
    EXPECT_LT(r->points[0].phase_rad, 1.0 * std::numbers::pi / 180);
    EXPECT_GT(r->bandwidth_Hz, 35.0);
    EXPECT_LT(r->bandwidth_Hz, 70.0);
    EXPECT_LT(r->points.back().phase_rad, r->points[0].phase_rad - 0.5);  // phase falls
  }
}

}  // namespace
}  // namespace isa::motion
