// A sweep in closed loop on the simulated plant (Table 4 sensors) with the state estimator
// and the SMC, through the demand pipeline exactly as the service runs it: HOLD, ACTIVE, a
// SWEEP measured against the estimated position. The result should look like the study's
// 1 mm frequency response: unity gain at low frequency and a -3 dB bandwidth near the
// force-limited ceiling (README: 55.9 Hz with ideal sensors against the true position).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "isa/control/sliding_mode_controller.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/motion/demand_pipeline.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::motion {
namespace {

TEST(ClosedLoopSweep, SmcOnThePlantHasASensibleBandwidth) {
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
  ASSERT_FALSE(validate(sweep, MotionBounds{}));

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
        ASSERT_TRUE(pipeline.start_motion(sweep, 1));
      }
    }
    const DemandPipeline::Output& out = pipeline.step(now, dt, frame, estimate.position_m);
    if (mode == PipelineMode::kOpenLoop) {
      smc.reset(out.demand);
      plant.apply_valve_command(0.0);
    } else {
      plant.apply_valve_command(smc.step(frame, estimate, out.demand, dt).spool_demand_m);
    }
    plant.advance();
    now += period_ns;
  }
  ASSERT_EQ(pipeline.motion().phase(), MotionPhase::kCompleted);
  const auto points = pipeline.motion().sweep_points();
  ASSERT_EQ(points.size(), 14u);
  double bandwidth_Hz = 0.0;
  const double half_power = 1.0 / std::sqrt(2.0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::printf("%6.2f Hz  gain %.3f  phase %7.1f deg\n", points[k].frequency_Hz, points[k].gain,
                points[k].phase_rad * 180 / std::numbers::pi);
    if (bandwidth_Hz == 0.0 && k > 0 && points[k].gain < half_power) {
      // Interpolated in log frequency between the points either side of -3 dB.
      const SweepPoint& a = points[k - 1];
      const SweepPoint& b = points[k];
      const double f = (a.gain - half_power) / (a.gain - b.gain);
      bandwidth_Hz = a.frequency_Hz * std::pow(b.frequency_Hz / a.frequency_Hz, f);
    }
  }
  std::printf("-3 dB bandwidth %.1f Hz, %.2f s simulated\n", bandwidth_Hz, now * 1e-9);
  EXPECT_NEAR(points[0].gain, 1.0, 0.02);
  EXPECT_GT(points[0].phase_rad, -5.0 * std::numbers::pi / 180);
  EXPECT_LT(points[0].phase_rad, 1.0 * std::numbers::pi / 180);
  EXPECT_GT(bandwidth_Hz, 35.0);
  EXPECT_LT(bandwidth_Hz, 70.0);
  // The phase falls with frequency.
  EXPECT_LT(points.back().phase_rad, points[0].phase_rad - 0.5);
}

}  // namespace
}  // namespace isa::motion
