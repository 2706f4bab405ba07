// State estimator: closed loop against the simulated ISA with the Table 4 sensor model and its
// seeded noise, compared with the plant's true state; mass mismatch, external force, series
// compliance, end stop, encoder latency; bad inputs, parameters and allocation.
//
// The loop is closed by a test-only linear controller on the sensor frame alone (not on the
// estimate), so the plant's motion does not depend on the estimator being tested:
//   u = Kp (r - y_encoder) - Ka F_loadcell / m_n.
// A pure proportional loop on the 1 kHz encoder rings at the ~65 Hz hydraulic mode for any
// useful Kp (its damping is a few percent); the load-cell acceleration feedback (the linear
// controller's structure, Sec. 4) damps it, giving a clean 4 mm step (rise ~15 ms, no
// overshoot, no saturation) with peak velocity ~0.27 m/s and acceleration ~67 m/s^2.
#include "isa/control/state_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "allocation_counter.hpp"  // the binary's one replaced operator new
#include "isa/config/field_visitor.hpp"
#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "validation_message.hpp"

namespace isa::control {
namespace {

using plant::kPistonVelocity;
using Status = StateEstimator::Status;

constexpr double kPeriod_s = 100e-6;
constexpr double kNominalMass_kg = 77.0;
constexpr double kPi = std::numbers::pi;

// Test-only position loop (see the file comment). Gains: spool metres per metre of error, and
// per m/s^2 of load-cell acceleration.
constexpr double kLoopKp = 0.1;
constexpr double kLoopKa_s2 = 3e-6;

double loop_command(const plant::SensorFrame& frame, double target_m) {
  return kLoopKp * (target_m - frame.piston_position_m) -
         kLoopKa_s2 * frame.force_N / kNominalMass_kg;
}

// Table 4 sensors with the shipped noise levels, seeded.
plant::PlantParams noisy_plant_params() {
  plant::PlantParams p = plant::default_plant_params();
  p.sensors.ideal = false;
  p.sensors.noise_enabled = true;
  p.sensors.noise_seed = 7;
  return p;
}

// The controller's nominal copy: always the default (77 kg, rigid) parameter set.
const NominalModel& nominal_model() {
  static const NominalModel model(plant::default_plant_params());
  return model;
}

struct Errors {
  double velocity_rms_m_s = 0.0;
  double velocity_peak_m_s = 0.0;
  double velocity_mean_m_s = 0.0;
  double acceleration_rms_m_s2 = 0.0;
  double acceleration_peak_m_s2 = 0.0;
  double acceleration_mean_m_s2 = 0.0;
  double position_peak_m = 0.0;
  double true_velocity_peak_m_s = 0.0;
  double true_acceleration_peak_m_s2 = 0.0;
  long samples = 0;

  void add(double ey, double ev, double ea, double v, double a) {
    velocity_rms_m_s += ev * ev;  // sums until finish()
    acceleration_rms_m_s2 += ea * ea;
    velocity_mean_m_s += ev;
    acceleration_mean_m_s2 += ea;
    velocity_peak_m_s = std::max(velocity_peak_m_s, std::abs(ev));
    acceleration_peak_m_s2 = std::max(acceleration_peak_m_s2, std::abs(ea));
    position_peak_m = std::max(position_peak_m, std::abs(ey));
    true_velocity_peak_m_s = std::max(true_velocity_peak_m_s, std::abs(v));
    true_acceleration_peak_m_s2 = std::max(true_acceleration_peak_m_s2, std::abs(a));
    ++samples;
  }
  void finish() {
    if (samples == 0) return;
    velocity_rms_m_s = std::sqrt(velocity_rms_m_s / samples);
    acceleration_rms_m_s2 = std::sqrt(acceleration_rms_m_s2 / samples);
    velocity_mean_m_s /= samples;
    acceleration_mean_m_s2 /= samples;
  }
};

// Prints one line (std::cout) with the errors, for the record.
void print(const std::string& name, const Errors& e) {
  char line[320];
  std::snprintf(
      line, sizeof line,
      "[StateEstimator] %-34s velocity error RMS %7.3f mm/s peak %8.3f mm/s | acceleration "
      "error RMS %7.3f m/s^2 peak %8.3f m/s^2 | true peaks %5.0f mm/s %6.1f m/s^2",
      name.c_str(), 1e3 * e.velocity_rms_m_s, 1e3 * e.velocity_peak_m_s, e.acceleration_rms_m_s2,
      e.acceleration_peak_m_s2, 1e3 * e.true_velocity_peak_m_s, e.true_acceleration_peak_m_s2);
  std::cout << line << std::endl;
}

struct Scenario {
  plant::PlantParams plant = noisy_plant_params();
  StateEstimator::Params estimator;
  double start_position_m = 0.05;
  double duration_s = 0.3;
  double window_from_s = 0.02;  // errors are taken from here to the end...
  double split_s = 1e9;         // ... into `first` before this time and `second` after
  double tail_s = 0.05;         // and the last tail_s into `tail`
  double external_force_N = 0.0;
  double external_force_from_s = 0.0;
};

struct Result {
  Errors all, first, second, tail;
  StateEstimator::Output final_output;
  StateEstimator::State final_state;
  bool finite = true;
};

template <class Demand>
Result simulate(const Scenario& sc, Demand demand) {
  plant::SimulatedPlant plant(sc.plant, sc.start_position_m);
  StateEstimator estimator(nominal_model(), sc.estimator);
  estimator.reset(plant.sensor_frame());
  Result r;
  const long periods = std::lround(sc.duration_s / kPeriod_s);
  for (long k = 0; k < periods; ++k) {
    const double t = static_cast<double>(k) * kPeriod_s;  // time of the frame in hand
    plant.apply_valve_command(loop_command(plant.sensor_frame(), demand(t)));
    if (sc.external_force_N != 0.0 && t >= sc.external_force_from_s) {
      plant.set_external_force(sc.external_force_N);
    }
    plant.advance();
    const StateEstimate e = estimator.step(plant.sensor_frame(), kPeriod_s);
    const double now = plant.time_s();
    const double y = plant.state()[plant::kPistonPosition];
    const double v = plant.state()[kPistonVelocity];
    const double a = plant.signals().piston_acceleration_m_s2;
    if (!std::isfinite(e.position_m) || !std::isfinite(e.velocity_m_s) ||
        !std::isfinite(e.acceleration_m_s2)) {
      r.finite = false;
    }
    if (now < sc.window_from_s) continue;
    const double ey = e.position_m - y, ev = e.velocity_m_s - v, ea = e.acceleration_m_s2 - a;
    r.all.add(ey, ev, ea, v, a);
    (now < sc.split_s ? r.first : r.second).add(ey, ev, ea, v, a);
    if (now > sc.duration_s - sc.tail_s) r.tail.add(ey, ev, ea, v, a);
  }
  for (Errors* e : {&r.all, &r.first, &r.second, &r.tail}) e->finish();
  r.final_output = estimator.output();
  r.final_state = estimator.state();
  return r;
}

// Demands: a 4 mm step at 20 ms (optionally back at `back_s`), and a 1 mm 10 Hz sine.
auto step_demand(double back_s = 1e9) {
  return [back_s](double t) { return (t >= 0.02 && t < back_s) ? 0.054 : 0.05; };
}
auto sine_demand() {
  return [](double t) {
    return t < 0.02 ? 0.05 : 0.05 + 1e-3 * std::sin(2.0 * kPi * 10.0 * (t - 0.02));
  };
}
Scenario sine_scenario() {
  Scenario sc;
  sc.duration_s = 0.52;  // five periods
  return sc;
}

// --- Closed loop, nominal plant (77 kg), Table 4 sensors with noise ---------------------------

TEST(StateEstimatorClosedLoop, FourMillimetreStepNominalMass) {
  const Result r = simulate(Scenario{}, step_demand());
  print("4 mm step, 77 kg", r.all);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(r.all.velocity_rms_m_s, 5e-3);  // the requirement
  // Measured (seed 7, valve delay 0.2 ms): 0.16 mm/s RMS, 1.6 mm/s peak, 0.11 / 1.8 m/s^2
  // (with the 0.3 ms delay: 0.21, 4.6, 0.26 / 6.0). Both peaks are one
  // encoder sample at the onset of the first motion, where the mass estimate takes its first
  // step from quantisation-limited data; after it, errors are ~0.4 mm/s and ~0.3 m/s^2.
  // Bounds: measured plus a margin.
  EXPECT_LE(r.all.velocity_rms_m_s, 0.3e-3);
  EXPECT_LE(r.all.velocity_peak_m_s, 6.0e-3);
  EXPECT_LE(r.all.acceleration_rms_m_s2, 0.35);
  EXPECT_LE(r.all.acceleration_peak_m_s2, 7.5);
  EXPECT_LE(r.all.position_peak_m, 5e-6);
  EXPECT_GT(r.all.true_velocity_peak_m_s, 0.2);  // it did move
  EXPECT_NEAR(r.final_output.mass_ratio, 1.0, 0.01);
}

TEST(StateEstimatorClosedLoop, OneMillimetreTenHertzSineNominalMass) {
  const Result r = simulate(sine_scenario(), sine_demand());
  print("1 mm 10 Hz sine, 77 kg", r.all);
  ASSERT_TRUE(r.finite);
  EXPECT_LE(r.all.velocity_rms_m_s, 5e-3);  // the requirement
  // Measured (valve delay 0.2 ms): 0.14 mm/s RMS, 0.91 mm/s peak, 0.056 / 0.52 m/s^2.
  EXPECT_LE(r.all.velocity_rms_m_s, 0.16e-3);
  EXPECT_LE(r.all.velocity_peak_m_s, 1.2e-3);
  EXPECT_LE(r.all.acceleration_rms_m_s2, 0.07);
  EXPECT_LE(r.all.acceleration_peak_m_s2, 0.7);
  EXPECT_GT(r.all.true_velocity_peak_m_s, 0.03);
  EXPECT_NEAR(r.final_output.mass_ratio, 1.0, 0.02);
}

// --- Mass mismatch: plant 2x and 0.5x, estimator nominal --------------------------------------

struct MismatchCase {
  double mass_ratio;
  double first_velocity_peak_bound_m_s;  // first motion: the mass is being learned
  double first_acceleration_peak_bound_m_s2;
  double second_velocity_peak_bound_m_s;  // the motion after: learned
  double second_acceleration_peak_bound_m_s2;
  double fixed_velocity_peak_bound_m_s;  // without mass adaptation
  double fixed_acceleration_peak_bound_m_s2;
  double sine_velocity_peak_bound_m_s;
  double sine_acceleration_peak_bound_m_s2;
};

void run_mismatch(const MismatchCase& c) {
  Scenario sc;
  sc.plant.load.mass_kg = c.mass_ratio * kNominalMass_kg;
  sc.duration_s = 0.32;
  sc.split_s = 0.17;
  const auto demand = step_demand(0.17);  // up at 20 ms, back down at 170 ms
  const Result r = simulate(sc, demand);
  const std::string m = std::to_string(c.mass_ratio).substr(0, 3) + "x mass";
  print("step up (learning), " + m, r.first);
  print("step down (learned), " + m, r.second);
  std::cout << "[StateEstimator] " << m << ": estimated mass ratio " << r.final_output.mass_ratio
            << std::endl;
  ASSERT_TRUE(r.finite);
  EXPECT_NEAR(r.final_output.mass_ratio, c.mass_ratio, 0.02 * c.mass_ratio);
  EXPECT_LE(r.all.velocity_rms_m_s, 5e-3);
  EXPECT_LE(r.first.velocity_peak_m_s, c.first_velocity_peak_bound_m_s);
  EXPECT_LE(r.first.acceleration_peak_m_s2, c.first_acceleration_peak_bound_m_s2);
  EXPECT_LE(r.second.velocity_peak_m_s, c.second_velocity_peak_bound_m_s);
  EXPECT_LE(r.second.acceleration_peak_m_s2, c.second_acceleration_peak_bound_m_s2);
  EXPECT_LE(r.second.velocity_rms_m_s, 0.3e-3);

  // The same with the mass fixed at nominal: only d absorbs the error.
  sc.estimator.mass_adaptation_enabled = false;
  const Result f = simulate(sc, demand);
  print("both steps, mass fixed, " + m, f.all);
  ASSERT_TRUE(f.finite);
  EXPECT_LE(f.all.velocity_peak_m_s, c.fixed_velocity_peak_bound_m_s);
  EXPECT_LE(f.all.acceleration_peak_m_s2, c.fixed_acceleration_peak_bound_m_s2);
  EXPECT_LE(f.all.velocity_rms_m_s, 25e-3);

  const Result s = [&] {
    Scenario ss = sine_scenario();
    ss.plant.load.mass_kg = sc.plant.load.mass_kg;
    return simulate(ss, sine_demand());
  }();
  print("1 mm 10 Hz sine, " + m, s.all);
  ASSERT_TRUE(s.finite);
  EXPECT_LE(s.all.velocity_rms_m_s, 0.3e-3);
  EXPECT_LE(s.all.velocity_peak_m_s, c.sine_velocity_peak_bound_m_s);
  EXPECT_LE(s.all.acceleration_peak_m_s2, c.sine_acceleration_peak_bound_m_s2);
}

// Bounds: measured (seed 7, valve delay 0.2 ms) plus a margin. Measured, learning / learned /
// mass fixed / sine:
//   2x:   4.7 / 0.41 / 76 / 2.2 mm/s peak,   8.3 / 0.13 / 34 / 1.7 m/s^2 peak
//   0.5x: 6.8 / 0.36 / 110 / 5.0 mm/s peak,  16 / 0.30 / 53 / 2.9 m/s^2 peak
TEST(StateEstimatorMassMismatch, TwiceNominalMass) {
  run_mismatch({2.0, 6.0e-3, 11.0, 0.6e-3, 0.2, 95e-3, 42.0, 3.5e-3, 2.8});
}

TEST(StateEstimatorMassMismatch, HalfNominalMass) {
  run_mismatch({0.5, 16e-3, 20.0, 0.45e-3, 0.4, 140e-3, 65.0, 6.0e-3, 3.8});
}

// --- External force on the load --------------------------------------------------------------

TEST(StateEstimatorDisturbance, ConstantExternalForceIsAbsorbedByTheDisturbanceState) {
  Scenario sc;
  sc.duration_s = 0.4;
  sc.external_force_N = 1000.0;  // on the load, opposing extension, from 20 ms
  sc.external_force_from_s = 0.02;
  sc.tail_s = 0.1;
  const Result r = simulate(sc, [](double) { return 0.05; });
  print("1 kN force step, hold", r.all);
  print("1 kN force, last 100 ms", r.tail);
  ASSERT_TRUE(r.finite);
  // d -> -F/m: the load cell reads the 1 kN that holds the load, which is no acceleration.
  EXPECT_NEAR(r.final_output.disturbance_acceleration_m_s2, -1000.0 / kNominalMass_kg, 0.3);
  EXPECT_LT(std::abs(r.tail.velocity_mean_m_s), 0.05e-3);
  EXPECT_LT(r.tail.velocity_rms_m_s, 0.2e-3);
  EXPECT_LT(std::abs(r.tail.acceleration_mean_m_s2), 0.05);
  // The step itself is unmeasured until the hydraulics answer it (the load cell reads the
  // rod, not the load's contact): measured 28 mm/s peak for a few ms.
  EXPECT_LT(r.all.velocity_peak_m_s, 35e-3);
  EXPECT_NEAR(r.final_output.mass_ratio, 1.0, 0.01);  // a force is not a mass
}

TEST(StateEstimatorDisturbance, ExternalForceDuringMotionWithHeavyLoad) {
  Scenario sc;
  sc.plant.load.mass_kg = 2.0 * kNominalMass_kg;
  sc.external_force_N = -800.0;  // pulls the load out
  sc.external_force_from_s = 0.0;
  sc.window_from_s = 0.05;
  sc.duration_s = 0.45;
  sc.split_s = 0.25;
  const Result r =
      simulate(sc, [](double t) { return t < 0.1 ? 0.05 : (t < 0.25 ? 0.054 : 0.05); });
  print("2x mass, -800 N, two steps", r.all);
  print("2x mass, -800 N, second step", r.second);
  ASSERT_TRUE(r.finite);
  EXPECT_NEAR(r.final_output.mass_ratio, 2.0, 0.06);
  EXPECT_LT(r.second.velocity_peak_m_s, 2e-3);
  EXPECT_LT(std::abs(r.tail.velocity_mean_m_s), 0.1e-3);
}

TEST(StateEstimatorDisturbance, ForceStepAfterTheMassWasLearnedLeavesItAlone) {
  Scenario sc;
  sc.plant.load.mass_kg = 2.0 * kNominalMass_kg;
  sc.external_force_N = 1000.0;
  sc.external_force_from_s = 0.2;  // after a step has taught the estimator the mass
  sc.duration_s = 0.5;
  sc.split_s = 0.2;
  sc.tail_s = 0.1;
  const Result r = simulate(sc, step_demand());
  print("2x mass, 1 kN step at rest after a step", r.second);
  ASSERT_TRUE(r.finite);
  EXPECT_NEAR(r.final_output.mass_ratio, 2.0, 0.06);
  EXPECT_NEAR(r.final_output.disturbance_acceleration_m_s2, -1000.0 / (2.0 * kNominalMass_kg), 0.3);
  EXPECT_LT(std::abs(r.tail.velocity_mean_m_s), 0.05e-3);
}

// --- Which force: load cell versus chamber pressures ------------------------------------------

TEST(StateEstimatorForceSource, LoadCellBeatsChamberPressures) {
  for (const bool sine : {false, true}) {
    Scenario load_cell = sine ? sine_scenario() : Scenario{};
    Scenario pressures = load_cell;
    pressures.estimator.force_source = StateEstimator::ForceSource::kChamberPressures;
    const auto run = [&](const Scenario& sc) {
      return sine ? simulate(sc, sine_demand()) : simulate(sc, step_demand());
    };
    const Result a = run(load_cell);
    const Result b = run(pressures);
    const std::string what = sine ? "sine" : "step";
    print(what + ", force from load cell", a.all);
    print(what + ", force from pressures", b.all);
    ASSERT_TRUE(a.finite && b.finite);
    EXPECT_LT(a.all.velocity_rms_m_s, b.all.velocity_rms_m_s);
    EXPECT_LT(a.all.acceleration_rms_m_s2, b.all.acceleration_rms_m_s2);
    EXPECT_LT(b.all.velocity_rms_m_s, 5e-3);  // pressures still work, only less well
  }
}

// --- Series compliance (test rig, Sec. 6) and end stops: bounded, less accurate ---------------

TEST(StateEstimatorRobustness, SeriesComplianceStaysBounded) {
  for (const bool sine : {false, true}) {
    Scenario sc = sine ? sine_scenario() : Scenario{};
    sc.plant.load.compliance.enabled = true;  // the load cell reads the spring force
    sc.duration_s += 0.2;                     // and then rests
    sc.tail_s = 0.1;
    const Result r =
        sine
            ? simulate(sc,
                       [](double t) {
                         return t < 0.52
                                    ? 0.05 + (t < 0.02 ? 0.0
                                                       : 1e-3 * std::sin(2 * kPi * 10 * (t - 0.02)))
                                    : 0.05;
                       })
            : simulate(sc, step_demand());
    const std::string what = sine ? "compliance, sine" : "compliance, step";
    print(what, r.all);
    print(what + ", resting", r.tail);
    std::cout << "[StateEstimator] " << what << ": mass ratio " << r.final_output.mass_ratio
              << std::endl;
    ASSERT_TRUE(r.finite);
    // Bounded: the errors stay within the motion's own scale, and vanish at rest.
    EXPECT_LT(r.all.velocity_peak_m_s, 0.4);
    EXPECT_LT(r.all.velocity_rms_m_s, 30e-3);
    EXPECT_LT(r.all.acceleration_peak_m_s2, 300.0);
    EXPECT_LT(r.all.position_peak_m, 1e-3);
    // At rest the velocity is right again; the acceleration error there is the test loop's
    // ~1 kHz piston-on-spring oscillation, which a 1 kHz encoder cannot resolve: bounded by it.
    EXPECT_LT(r.tail.velocity_rms_m_s, 1e-3);
    EXPECT_LT(r.tail.acceleration_rms_m_s2, std::max(1.0, r.tail.true_acceleration_peak_m_s2));
  }
}

TEST(StateEstimatorRobustness, EndStopImpactStaysBounded) {
  Scenario sc;
  sc.start_position_m = 0.09;
  sc.duration_s = 0.4;
  sc.split_s = 0.2;
  sc.tail_s = 0.05;
  // Beyond the stroke: full spool into the 100 mm stop, held there, then back to 90 mm.
  const Result r = simulate(sc, [](double t) { return (t >= 0.02 && t < 0.2) ? 0.105 : 0.09; });
  print("into the end stop and back", r.all);
  print("end stop, back at rest", r.tail);
  ASSERT_TRUE(r.finite);
  EXPECT_GT(r.all.true_velocity_peak_m_s, 0.3);  // a real impact
  // The impact (~0.5 ms, ~2000 m/s^2, ~160 kN) saturates the load cell at -5 kN; the
  // estimate stops on the frame where it reaches the stop, a frame off the piston at worst,
  // so the peak error is of the order of the impact speed, never above it. Measured: 418 mm/s
  // peak against a 509 mm/s impact, 9.2 mm/s RMS.
  EXPECT_LT(r.all.velocity_peak_m_s, r.all.true_velocity_peak_m_s);
  EXPECT_LT(r.all.velocity_rms_m_s, 12e-3);
  EXPECT_LT(r.tail.velocity_rms_m_s, 0.5e-3);
  EXPECT_NEAR(r.final_output.mass_ratio, 1.0, 0.05);
}

// --- Encoder latency: the held sample was taken before the frame that first carries it -------

TEST(StateEstimatorLatency, DelayedEncoderSampleIsReferredToItsSampleInstant) {
  constexpr int kDelayPeriods = 5;  // 0.5 ms
  const auto run = [&](double configured_latency_s, int delay_periods) {
    plant::SimulatedPlant plant(noisy_plant_params(), 0.05);
    StateEstimator::Params params;
    params.position_latency_s = configured_latency_s;
    StateEstimator estimator(nominal_model(), params);
    // Frames whose encoder fields are those of `delay_periods` frames earlier.
    plant::SensorFrame history[16];
    for (auto& h : history) h = plant.sensor_frame();
    estimator.reset(plant.sensor_frame());
    Errors e;
    const auto demand = sine_demand();
    for (long k = 0; k < 5200; ++k) {
      plant.apply_valve_command(loop_command(plant.sensor_frame(), demand(k * kPeriod_s)));
      plant.advance();
      history[k % 16] = plant.sensor_frame();
      plant::SensorFrame frame = plant.sensor_frame();
      const plant::SensorFrame& old = history[(k + 16 - delay_periods) % 16];
      frame.piston_position_m = old.piston_position_m;
      frame.position_sample_count = old.position_sample_count;
      const StateEstimate s = estimator.step(frame, kPeriod_s);
      if (plant.time_s() >= 0.02) {
        e.add(0.0, s.velocity_m_s - plant.state()[kPistonVelocity],
              s.acceleration_m_s2 - plant.signals().piston_acceleration_m_s2, 0.0, 0.0);
      }
    }
    e.finish();
    return e;
  };
  const Errors undelayed = run(0.0, 0);
  const Errors compensated = run(kDelayPeriods * kPeriod_s, kDelayPeriods);
  const Errors ignored = run(0.0, kDelayPeriods);
  print("sine, encoder undelayed", undelayed);
  print("sine, 0.5 ms latency compensated", compensated);
  print("sine, 0.5 ms latency ignored", ignored);
  EXPECT_LT(compensated.velocity_rms_m_s, 1.5 * undelayed.velocity_rms_m_s);
  EXPECT_LT(compensated.velocity_rms_m_s, 0.5 * ignored.velocity_rms_m_s);
}

// --- Filter design ----------------------------------------------------------------------------

TEST(StateEstimatorGains, SteadyStateFilterIsStableNearSeventyFiveHertz) {
  const StateEstimator estimator(nominal_model(), StateEstimator::Params{});
  const StateEstimator::Gains& k = estimator.gains();
  const double t = 1e-3;  // encoder period: the filter's error dynamics, sample to sample
  Eigen::Matrix3d phi;
  phi << 1, t, t * t / 2, 0, 1, t, 0, 0, 1;
  Eigen::Matrix3d i_kh = Eigen::Matrix3d::Identity();
  i_kh(0, 0) -= k.position;
  i_kh(1, 0) -= k.velocity_1_s;
  i_kh(2, 0) -= k.disturbance_1_s2;
  const Eigen::EigenSolver<Eigen::Matrix3d> solver(phi * i_kh);
  double slowest_hz = 1e9, largest = 0.0;
  for (int i = 0; i < 3; ++i) {
    const std::complex<double> z = solver.eigenvalues()[i];
    largest = std::max(largest, std::abs(z));
    slowest_hz = std::min(slowest_hz, std::abs(std::log(z)) / t / (2 * kPi));
  }
  std::cout << "[StateEstimator] gains K = [" << k.position << ", " << k.velocity_1_s << " 1/s, "
            << k.disturbance_1_s2 << " 1/s^2], poles |z| <= " << largest << ", slowest "
            << slowest_hz << " Hz" << std::endl;
  EXPECT_LT(largest, 0.9);
  EXPECT_GT(slowest_hz, 60.0);
  EXPECT_LT(slowest_hz, 90.0);
  EXPECT_GT(k.position, 0.0);
  EXPECT_LT(k.position, 1.0);
}

TEST(StateEstimatorGains, SameInputsGiveTheSameEstimates) {
  const Result a = simulate(Scenario{}, step_demand());
  const Result b = simulate(Scenario{}, step_demand());
  EXPECT_EQ(a.all.velocity_rms_m_s, b.all.velocity_rms_m_s);
  EXPECT_EQ(a.final_output.estimate.position_m, b.final_output.estimate.position_m);
  EXPECT_EQ(a.final_output.mass_ratio, b.final_output.mass_ratio);
}

// --- Inputs the real-time path must survive ---------------------------------------------------

plant::SensorFrame rest_frame(double position_m, std::uint32_t count) {
  plant::SensorFrame f;
  f.piston_position_m = position_m;
  f.position_sample_count = count;
  return f;
}

TEST(StateEstimatorInputs, FirstFrameInitialisesAtRest) {
  StateEstimator estimator(nominal_model(), StateEstimator::Params{});
  plant::SensorFrame f = rest_frame(0.03, 1);
  f.force_N = 770.0;  // holding a load: zero acceleration at rest, d = -10 m/s^2
  const StateEstimate e = estimator.step(f, kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kInitialised);
  EXPECT_DOUBLE_EQ(e.position_m, 0.03);
  EXPECT_DOUBLE_EQ(e.velocity_m_s, 0.0);
  EXPECT_NEAR(e.acceleration_m_s2, 0.0, 1e-12);
  EXPECT_NEAR(estimator.output().disturbance_acceleration_m_s2, -10.0, 1e-12);
  // Held there, it stays there.
  for (int k = 0; k < 1000; ++k) estimator.step(f, kPeriod_s);
  EXPECT_NEAR(estimator.estimate().position_m, 0.03, 1e-12);
  EXPECT_NEAR(estimator.estimate().velocity_m_s, 0.0, 1e-12);
}

TEST(StateEstimatorInputs, CorrectsOnlyWhenANewEncoderSampleArrives) {
  StateEstimator estimator(nominal_model(), StateEstimator::Params{});
  estimator.step(rest_frame(0.03, 1), kPeriod_s);
  // The encoder now reads 10 um further but the count has not moved: a held value, ignored.
  estimator.step(rest_frame(0.03001, 1), kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kPredicted);
  EXPECT_DOUBLE_EQ(estimator.estimate().position_m, 0.03);
  // A new sample: corrected by K_y times the 10 um innovation.
  estimator.step(rest_frame(0.03001, 2), kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kCorrected);
  EXPECT_NEAR(estimator.output().innovation_m, 10e-6, 1e-12);
  EXPECT_NEAR(estimator.estimate().position_m, 0.03 + estimator.gains().position * 10e-6, 1e-12);
  EXPECT_NEAR(estimator.estimate().velocity_m_s, estimator.gains().velocity_1_s * 10e-6, 1e-12);
}

TEST(StateEstimatorInputs, RejectsBadPeriodsAndNonFiniteReadings) {
  StateEstimator estimator(nominal_model(), StateEstimator::Params{});
  estimator.step(rest_frame(0.03, 1), kPeriod_s);
  const StateEstimate before = estimator.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::uint64_t rejected = 0;
  for (const double dt : {0.0, -kPeriod_s, nan, inf, 1.0}) {
    estimator.step(rest_frame(0.031, 2), dt);
    EXPECT_EQ(estimator.output().status, Status::kInvalidPeriod) << "dt = " << dt;
    EXPECT_EQ(estimator.estimate().position_m, before.position_m);
    EXPECT_EQ(estimator.state().rejected_count, ++rejected);
  }
  plant::SensorFrame f = rest_frame(0.03, 1);
  f.force_N = nan;
  estimator.step(f, kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kInvalidForce);
  EXPECT_TRUE(std::isfinite(estimator.estimate().acceleration_m_s2));
  f = rest_frame(nan, 2);
  estimator.step(f, kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kInvalidPosition);
  EXPECT_TRUE(std::isfinite(estimator.estimate().position_m));
  EXPECT_EQ(estimator.state().rejected_count, rejected + 2);
  // Normal frames after the bad ones: back to normal.
  estimator.step(rest_frame(0.03, 3), kPeriod_s);
  EXPECT_EQ(estimator.output().status, Status::kCorrected);
  // A finite but absurd force (1e300 N) overflows the state: re-initialised, not NaN.
  f = rest_frame(0.03, 3);
  f.force_N = 1e300;
  estimator.step(f, kPeriod_s);
  estimator.step(rest_frame(0.03, 4), kPeriod_s);
  EXPECT_TRUE(std::isfinite(estimator.estimate().position_m));
  EXPECT_TRUE(std::isfinite(estimator.estimate().velocity_m_s));
}

TEST(StateEstimatorInputs, ResetKeepsTheMassEstimateUntilAskedToForgetIt) {
  Scenario sc;
  sc.plant.load.mass_kg = 2.0 * kNominalMass_kg;
  plant::SimulatedPlant plant(sc.plant, 0.05);
  StateEstimator estimator(nominal_model(), sc.estimator);
  estimator.reset(plant.sensor_frame());
  const auto demand = step_demand();
  for (long k = 0; k < 1500; ++k) {
    plant.apply_valve_command(loop_command(plant.sensor_frame(), demand(k * kPeriod_s)));
    plant.advance();
    estimator.step(plant.sensor_frame(), kPeriod_s);
  }
  ASSERT_NEAR(estimator.output().mass_ratio, 2.0, 0.04);
  estimator.reset(plant.sensor_frame());
  EXPECT_NEAR(estimator.output().mass_ratio, 2.0, 0.04);
  EXPECT_DOUBLE_EQ(estimator.estimate().velocity_m_s, 0.0);
  const double acceleration = estimator.estimate().acceleration_m_s2;
  estimator.reset_mass_estimate();
  EXPECT_DOUBLE_EQ(estimator.output().mass_ratio, 1.0);
  EXPECT_NEAR(estimator.estimate().acceleration_m_s2, acceleration, 1e-9);  // continuous
}

// --- Real time: no allocation in step() -------------------------------------------------------

TEST(StateEstimatorRealTime, StepAllocatesNothing) {
  for (const auto source :
       {StateEstimator::ForceSource::kLoadCell, StateEstimator::ForceSource::kChamberPressures}) {
    StateEstimator::Params params;
    params.force_source = source;
    params.position_latency_s = 0.2e-3;
    plant::PlantParams plant_params = noisy_plant_params();
    plant_params.load.mass_kg = 2.0 * kNominalMass_kg;  // so the mass estimate adapts too
    plant::SimulatedPlant plant(plant_params, 0.05);
    StateEstimator estimator(nominal_model(), params);
    const auto demand = step_demand();
    long steps = 0;
    std::int64_t allocations = 0;
    double learned_mass_ratio = 1.0;
    for (long k = 0; k < 3000; ++k) {
      plant.apply_valve_command(loop_command(plant.sensor_frame(), demand(k * kPeriod_s)));
      plant.advance();
      plant::SensorFrame frame = plant.sensor_frame();
      if (k == 1000) frame.force_N = std::numeric_limits<double>::quiet_NaN();
      const double dt = k == 1500 ? -1.0 : kPeriod_s;
      const testing::AllocationCounter counter;  // counts only the estimator's calls
      estimator.step(frame, dt);
      if (k == 2000) estimator.reset(frame);
      if (k == 2499) learned_mass_ratio = estimator.output().mass_ratio;
      if (k == 2500) estimator.reset_mass_estimate();
      allocations += counter.allocations();
      ++steps;
    }
    EXPECT_EQ(allocations, 0) << "over " << steps << " steps";
    EXPECT_GT(learned_mass_ratio, 1.5);  // the adaptive path ran
  }
  // The counter does count (a check of the test itself; a new-expression could be elided).
  const testing::AllocationCounter counter;
  void* probe = ::operator new(64);
  const std::int64_t counted = counter.allocations();
  ::operator delete(probe);
  EXPECT_EQ(counted, 1);
}

// --- Configuration ----------------------------------------------------------------------------

using testing::validation_message;

TEST(StateEstimatorParams, DefaultsAreValid) {
  EXPECT_NO_THROW(StateEstimator::Params{}.validate());
}

TEST(StateEstimatorParams, RejectionNamesFieldValueAndRange) {
  StateEstimator::Params p;
  p.period_s = -1e-4;
  EXPECT_EQ(validation_message(p),
            "state estimator parameters: period_s = -1e-04 is outside the allowed range "
            "[1e-06, 0.01]");
  p = {};
  p.disturbance_jerk_density_m_s3_rt_Hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validation_message(p).find("disturbance_jerk_density_m_s3_rt_Hz = nan is outside the "
                                       "allowed range [0.001, 1e+05]"),
            std::string::npos)
      << validation_message(p);
  p = {};
  p.force_source = static_cast<StateEstimator::ForceSource>(3);
  EXPECT_NE(validation_message(p).find("force_source = 3 is outside the allowed range [0, 1]"),
            std::string::npos);
  p = {};
  p.mass_ratio_min = 1.5;
  EXPECT_NE(
      validation_message(p).find("mass_ratio_min = 1.5 is outside the allowed range [0.01, 1]"),
      std::string::npos);
}

TEST(StateEstimatorParams, CrossFieldRulesNameBothFields) {
  StateEstimator::Params p;
  p.position_latency_s = 2e-3;
  EXPECT_EQ(validation_message(p),
            "state estimator parameters: position_latency_s = 0.002 must not exceed "
            "position_sample_period_s = 0.001");
  p = {};
  p.position_sample_period_s = 50e-6;
  EXPECT_NE(
      validation_message(p).find("position_sample_period_s = 5e-05 must be at least period_s = "
                                 "1e-04"),
      std::string::npos)
      << validation_message(p);
  p = {};
  p.position_resolution_m = 0.0;
  EXPECT_NE(validation_message(p).find("position_resolution_m = 0"), std::string::npos);
}

TEST(StateEstimatorParams, EveryProblemIsReportedAtOnce) {
  StateEstimator::Params p;
  p.period_s = 0.0;
  p.force_noise_std_N = -1.0;
  p.max_period_s = 10.0;
  const std::string message = validation_message(p);
  EXPECT_NE(message.find("period_s = 0"), std::string::npos);
  EXPECT_NE(message.find("force_noise_std_N = -1"), std::string::npos);
  EXPECT_NE(message.find("max_period_s = 10"), std::string::npos);
}

TEST(StateEstimatorParams, ConstructorRejectsBadParamsAndBadNominalModel) {
  StateEstimator::Params p;
  p.position_noise_std_m = -1.0;
  EXPECT_THROW(StateEstimator(nominal_model(), p), config::ConfigError);
  plant::PlantParams massless = plant::default_plant_params();
  massless.load.mass_kg = 0.0;
  const NominalModel bad(massless);
  try {
    StateEstimator estimator(bad, StateEstimator::Params{});
    FAIL() << "no exception";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace isa::control
