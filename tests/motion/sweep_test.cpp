// The stepped-sine sweep against known linear systems simulated in the test (discrete time,
// so their exact frequency response is known): gain and phase at every frequency, the
// unwrapped phase of a long delay, a continuous position demand across frequency changes.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include "continuity.hpp"
#include "isa/motion/motion_runner.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::motion {
namespace {

using testing::kPeriodNs;
using testing::kPeriodS;
using Complex = std::complex<double>;

MotionSpec sweep_spec(double f0, double f1, std::uint32_t count, std::uint32_t settle,
                      std::uint32_t measure) {
  MotionSpec s;
  s.kind = MotionKind::kSweep;
  s.centre_position_m = 0.05;
  s.amplitude_m = 0.0005;
  s.start_frequency_Hz = f0;
  s.stop_frequency_Hz = f1;
  s.frequency_count = count;
  s.settle_cycles = settle;
  s.measure_cycles = measure;
  return s;
}

// A linear system in discrete time, y[k+1] from y[k], y[k-1] and the demand d[k]: the loop
// reads y[k] (as it reads the sensor before computing the demand), then applies d[k].
struct DiscreteSystem {
  double a1 = 0.0, a2 = 0.0, b0 = 1.0;  // y[k+1] = a1 y[k] + a2 y[k-1] + b0 d[k]
  int delay = 0;                        // extra samples of pure delay on d
  // Its frequency response from d to y: b0 z^-(1+delay) / (1 - a1 z^-1 - a2 z^-2).
  Complex response(double f) const {
    const Complex z1 = std::polar(1.0, -2 * std::numbers::pi * f * kPeriodS);
    return b0 * std::pow(z1, 1 + delay) / (1.0 - a1 * z1 - a2 * z1 * z1);
  }
};

struct SweepRun {
  std::vector<SweepPoint> points;
  testing::ContinuityCheck continuity;
  double seconds = 0.0;
};

SweepRun run_sweep(const MotionSpec& spec, const DiscreteSystem& sys) {
  const control::NominalModel model(plant::default_plant_params());
  MotionRunner runner(model, {});
  runner.hold(control::Demand{spec.centre_position_m, 0, 0, 0}, spec.centre_position_m);
  runner.start(spec, 1);
  const plant::SensorFrame frame = testing::nominal_frame();
  // history[i] = d[k - i]
  std::vector<double> history(static_cast<std::size_t>(sys.delay), spec.centre_position_m);
  double y = spec.centre_position_m, y_previous = y;
  SweepRun run;
  std::int64_t now = 0;
  for (; runner.phase() != MotionPhase::kCompleted && now < 600'000'000'000; now += kPeriodNs) {
    const control::Demand& d = runner.step(now, kPeriodS, runner.output(), frame, y);
    run.continuity.add(d);
    history.insert(history.begin(), d.position_m);
    const double delayed = history[static_cast<std::size_t>(sys.delay)];
    history.resize(static_cast<std::size_t>(sys.delay) + 1);
    const double next = sys.a1 * y + sys.a2 * y_previous +
                        sys.b0 * (delayed - spec.centre_position_m) +
                        (1.0 - sys.a1 - sys.a2) * spec.centre_position_m;
    y_previous = y;
    y = next;
  }
  EXPECT_EQ(runner.phase(), MotionPhase::kCompleted);
  run.points.assign(runner.sweep_points().begin(), runner.sweep_points().end());
  run.seconds = now * 1e-9;
  return run;
}

void expect_matches(const SweepRun& run, const MotionSpec& spec, const DiscreteSystem& sys,
                    double phase_offset_rad = 0.0) {
  ASSERT_EQ(run.points.size(), spec.frequency_count);
  for (std::uint32_t k = 0; k < spec.frequency_count; ++k) {
    const SweepPoint& p = run.points[k];
    EXPECT_NEAR(p.frequency_Hz, sweep_frequency_Hz(spec, k), 1e-9);
    const Complex h = sys.response(p.frequency_Hz);
    EXPECT_NEAR(p.gain / std::abs(h), 1.0, 0.01) << p.frequency_Hz << " Hz";
    EXPECT_NEAR((p.phase_rad - std::arg(h) - phase_offset_rad) * 180 / std::numbers::pi, 0.0, 1.0)
        << p.frequency_Hz << " Hz";
  }
}

TEST(Sweep, RecoversAFirstOrderLag) {
  // 5 ms time constant (-3 dB at 32 Hz).
  DiscreteSystem lag;
  lag.a1 = std::exp(-kPeriodS / 5e-3);
  lag.b0 = 1.0 - lag.a1;
  const MotionSpec spec = sweep_spec(2.0, 100.0, 8, 4, 4);
  const SweepRun run = run_sweep(spec, lag);
  expect_matches(run, spec, lag);
  // Well within the 1 % / 1 deg: print how close.
  double worst_gain = 0.0, worst_phase = 0.0;
  for (const SweepPoint& p : run.points) {
    const Complex h = lag.response(p.frequency_Hz);
    worst_gain = std::max(worst_gain, std::abs(p.gain / std::abs(h) - 1.0));
    worst_phase = std::max(worst_phase, std::abs(p.phase_rad - std::arg(h)));
  }
  std::printf("first-order lag: worst gain error %.2e, phase error %.2e deg, %.1f s simulated\n",
              worst_gain, worst_phase * 180 / std::numbers::pi, run.seconds);
  // Frequencies change at zero crossings: the position demand has no jump.
  EXPECT_LT(run.continuity.jump_m(), 1e-9);
}

TEST(Sweep, RecoversALightlyDampedSecondOrderSystem) {
  // Poles at 40 Hz, damping 0.3: resonant gain ~1.7 near 36 Hz, phase through -90 deg.
  const double wn = 2 * std::numbers::pi * 40.0, zeta = 0.3;
  const double r = std::exp(-zeta * wn * kPeriodS);
  const double theta = wn * std::sqrt(1 - zeta * zeta) * kPeriodS;
  DiscreteSystem second;
  second.a1 = 2 * r * std::cos(theta);
  second.a2 = -r * r;
  second.b0 = 1.0 - second.a1 - second.a2;  // unit DC gain
  const MotionSpec spec = sweep_spec(5.0, 120.0, 10, 12, 5);
  expect_matches(run_sweep(spec, second), spec, second);
}

TEST(Sweep, UnwrapsThePhaseOfALongDelay) {
  // 40 samples (4 ms) of delay: -288 deg at 200 Hz, past -180.
  DiscreteSystem delay;
  delay.a1 = 0.0;
  delay.delay = 39;
  const MotionSpec spec = sweep_spec(10.0, 200.0, 12, 2, 3);
  const SweepRun run = run_sweep(spec, delay);
  ASSERT_EQ(run.points.size(), 12u);
  for (const SweepPoint& p : run.points) {
    EXPECT_NEAR(p.gain, 1.0, 1e-6);
    EXPECT_NEAR(p.phase_rad, -2 * std::numbers::pi * p.frequency_Hz * 40 * kPeriodS, 1e-6);
  }
  EXPECT_LT(run.points.back().phase_rad, -std::numbers::pi);
}

}  // namespace
}  // namespace isa::motion
