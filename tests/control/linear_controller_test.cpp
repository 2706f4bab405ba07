// Linear baseline controller: the design on the linearised model (with and without the valve,
// its delay and the zero-order hold), the closed loop on the simulated plant, dual gain
// compensation, tuning validation, bumpless retuning, no allocation.
#include "isa/control/linear_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "allocation_counter.hpp"
#include "closed_loop.hpp"
#include "isa/plant/simulated_plant.hpp"
#include "validation_message.hpp"

namespace isa::control {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The linearised loop, built in the test from the plant parameters and the designed gains.
struct LinearisedLoop {
  double wn2;      // g0 [1/s^2]
  double c;        // sigma / m [1/s]
  double kv;       // [1/s]
  double kp;       // [1]
  double ka;       // [s^2]
  double omega_s;  // valve
  double zeta_s;
  double delay_s;
  double period_s;  // zero-order hold
  bool valve = true;

  // Plant y / x_s (Eq. 37).
  Complex plant(Complex s) const { return kv * wn2 / (s * (s * s + c * s + wn2)); }
  // Valve second order, transport delay and the controller's zero-order hold.
  Complex actuator(Complex s) const {
    if (!valve) return 1.0;
    const Complex second_order =
        omega_s * omega_s / (s * s + 2.0 * zeta_s * omega_s * s + omega_s * omega_s);
    const Complex hold = (1.0 - std::exp(-s * period_s)) / (s * period_s);
    return second_order * std::exp(-s * delay_s) * hold;
  }
  // Outer loop: Kp y / u' with the acceleration loop closed (the loop the design shapes).
  Complex outer(double w) const {
    const Complex s(0.0, w);
    const Complex g = actuator(s) * plant(s);
    return kp * g / (1.0 + ka * s * s * g);
  }
  // Broken at the valve command: every feedback path in the loop.
  Complex at_input(double w) const {
    const Complex s(0.0, w);
    return (kp + ka * s * s) * actuator(s) * plant(s);
  }
  // The acceleration loop alone.
  Complex inner(double w) const {
    const Complex s(0.0, w);
    return ka * s * s * actuator(s) * plant(s);
  }
};

struct Margins {
  double phase_margin_deg = INFINITY;  // the smallest over all unit-gain crossings
  double crossover_rad_s = NAN;
  double gain_margin_dB = INFINITY;  // the smallest over all -180 deg (mod 360) crossings
  double phase_crossover_rad_s = NAN;
};

// Gain and phase margins from a dense log sweep, the phase unwrapped step by step. A loop can
// cross unit gain or -180 deg several times (the acceleration feedback's zero): the worst
// crossing counts.
template <typename F>
Margins margins(F loop, double w_min = 1.0, double w_max = 2e5) {
  Margins m;
  const int n = 200000;
  const double ratio = std::pow(w_max / w_min, 1.0 / n);
  double w_prev = w_min;
  Complex l_prev = loop(w_prev);
  double phase_prev = std::arg(l_prev);
  const auto branch = [](double phase) { return std::floor((phase + kPi) / (2.0 * kPi)); };
  for (int i = 1; i <= n; ++i) {
    const double w = w_prev * ratio;
    const Complex l = loop(w);
    const double phase = phase_prev + std::arg(l / l_prev);
    const double mag_prev = std::abs(l_prev);
    const double mag = std::abs(l);
    if ((mag_prev - 1.0) * (mag - 1.0) <= 0.0 && mag_prev != mag) {
      const double f = std::log(mag_prev) / (std::log(mag_prev) - std::log(mag));
      const double at = phase_prev + f * (phase - phase_prev);
      const double pm = std::abs(std::remainder(at + kPi, 2.0 * kPi)) / kDeg;  // distance to -1
      if (pm < m.phase_margin_deg) {
        m.phase_margin_deg = pm;
        m.crossover_rad_s = w_prev * std::pow(ratio, f);
      }
    }
    if (branch(phase_prev) != branch(phase)) {
      const double target = -kPi + 2.0 * kPi * std::max(branch(phase_prev), branch(phase));
      const double f = (phase_prev - target) / (phase_prev - phase);
      const double mag_at = std::exp(std::log(mag_prev) + f * (std::log(mag) - std::log(mag_prev)));
      const double gm = -20.0 * std::log10(mag_at);
      if (mag_at < 1.0 && gm < m.gain_margin_dB) {
        m.gain_margin_dB = gm;
        m.phase_crossover_rad_s = w_prev * std::pow(ratio, f);
      }
    }
    w_prev = w;
    l_prev = l;
    phase_prev = phase;
  }
  return m;
}

LinearisedLoop linearised_loop(const plant::PlantParams& p, const LinearDesign& d) {
  // g0 at mid-stroke from the geometry, independently of NominalModel.
  const double a1 = kPi / 4.0 * p.geometry.piston_diameter_m * p.geometry.piston_diameter_m;
  const double a2 = a1 - kPi / 4.0 * p.geometry.rod_diameter_m * p.geometry.rod_diameter_m;
  const double v1 = p.geometry.dead_volume_1_m3 + a1 * p.geometry.stroke_m / 2.0;
  const double v2 = p.geometry.dead_volume_2_m3 + a2 * p.geometry.stroke_m / 2.0;
  const double g0 = p.fluid.bulk_modulus_Pa / p.load.mass_kg * (a1 * a1 / v1 + a2 * a2 / v2);
  return {g0,
          p.friction.viscous_N_s_m / p.load.mass_kg,
          d.velocity_gain_1_s,
          d.proportional_gain,
          d.acceleration_gain_s2,
          p.valve.natural_frequency_rad_s,
          p.valve.damping_ratio,
          p.valve.delay_s,
          p.integration.control_period_s};
}

// Step response of the linearised closed loop, sampled as the real one is: the controller runs
// every period on the sampled y and y'', its output is held (ZOH), delayed by the valve's
// transport delay and filtered by the valve's second order; the plant is Eq. (37). RK4 with
// 20 sub-steps per period.
testing::LoopTrace linear_step_response(const LinearisedLoop& l, double amplitude_m,
                                        double duration_s) {
  std::array<double, 5> x{};  // y, y', y'', x_s, x_s'
  const auto delay_periods = static_cast<std::size_t>(std::lround(l.delay_s / l.period_s));
  std::vector<double> pipeline(delay_periods + 1, 0.0);
  const int sub = 20;
  const double h = l.period_s / sub;
  const double b0 = l.kv * l.wn2;
  testing::LoopTrace trace;
  const auto f = [&](const std::array<double, 5>& s, double u) {
    const double drive = l.valve ? s[3] : u;
    return std::array<double, 5>{
        s[1], s[2], b0 * drive - l.wn2 * s[1] - l.c * s[2], s[4],
        l.omega_s * l.omega_s * (u - s[3]) - 2.0 * l.zeta_s * l.omega_s * s[4]};
  };
  const auto periods = static_cast<long>(std::lround(duration_s / l.period_s));
  for (long k = 0; k < periods; ++k) {
    const double u_now = l.kp * (amplitude_m - x[0]) - l.ka * x[2];
    std::rotate(pipeline.begin(), pipeline.begin() + 1, pipeline.end());
    pipeline.back() = u_now;
    const double u = l.valve ? pipeline.front() : u_now;
    for (int i = 0; i < sub; ++i) {
      const auto k1 = f(x, u);
      std::array<double, 5> t{};
      for (int j = 0; j < 5; ++j) t[j] = x[j] + 0.5 * h * k1[j];
      const auto k2 = f(t, u);
      for (int j = 0; j < 5; ++j) t[j] = x[j] + 0.5 * h * k2[j];
      const auto k3 = f(t, u);
      for (int j = 0; j < 5; ++j) t[j] = x[j] + h * k3[j];
      const auto k4 = f(t, u);
      for (int j = 0; j < 5; ++j) x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
    trace.time_s.push_back(static_cast<double>(k + 1) * l.period_s);
    trace.position_m.push_back(x[0]);
    trace.demand_m.push_back(amplitude_m);
    trace.spool_demand_m.push_back(u_now);
  }
  return trace;
}

using testing::validation_message;

TEST(LinearControllerDesign, GainsComeFromTheNominalModel) {
  const plant::PlantParams p = plant::default_plant_params();
  const NominalModel model(p);
  const LinearDesign d = design_linear_controller(model, LinearTuning{});
  const LinearisedLoop l = linearised_loop(p, d);
  std::printf("linear design: wn %.1f rad/s (%.2f Hz), zn %.4f, Kv %.1f 1/s (ext %.1f, ret %.1f)\n",
              d.natural_frequency_rad_s, d.natural_frequency_rad_s / (2 * kPi), d.open_loop_damping,
              d.velocity_gain_1_s, d.extension_velocity_gain_1_s, d.retraction_velocity_gain_1_s);
  std::printf(
      "  z' %.3f, q %.4f, wc %.1f rad/s, Kp %.4f m/m, Ka %.4e m/(m/s^2), predicted PM %.2f deg, "
      "GM %.2f dB\n",
      d.damping_ratio, d.crossover_ratio, d.crossover_rad_s, d.proportional_gain,
      d.acceleration_gain_s2, d.phase_margin_rad / kDeg, d.gain_margin_dB());
  // Mid-stroke volumes: ~65 Hz (the dead volumes alone would give ~196 Hz).
  EXPECT_NEAR(d.natural_frequency_rad_s, std::sqrt(l.wn2), 1e-9 * d.natural_frequency_rad_s);
  EXPECT_NEAR(d.natural_frequency_rad_s / (2 * kPi), 65.4, 0.5);
  EXPECT_NEAR(d.open_loop_damping, l.c / (2.0 * std::sqrt(l.wn2)), 1e-12);
  // Ka gives z' = zn + Ka Kv wn / 2 = 0.7.
  EXPECT_NEAR(d.open_loop_damping +
                  d.acceleration_gain_s2 * d.velocity_gain_1_s * d.natural_frequency_rad_s / 2.0,
              0.7, 1e-12);
  // q solves the phase condition for 60 deg (about 0.36 for z' = 0.7).
  const double q = d.crossover_ratio;
  EXPECT_NEAR(2.0 * 0.7 * q / (1.0 - q * q), std::tan(30.0 * kDeg), 1e-12);
  EXPECT_NEAR(q, 0.36, 0.005);
  // Matched-velocity lands: the two directions' gains agree within 1%.
  EXPECT_NEAR(d.extension_velocity_gain_1_s / d.retraction_velocity_gain_1_s, 1.0, 0.01);
  EXPECT_NEAR(d.phase_margin_rad, 60.0 * kDeg, 1e-12);
}

TEST(LinearControllerDesign, VelocityGainMatchesThePlant) {
  // Kv against the nonlinear plant: hold the spool (no load, mid-stroke) and measure the mean
  // steady velocity. Eq. 39 (the default): v(x_b) / x_b at the dual-gain breakpoint; the
  // incremental option: the secant of two openings inside the linear region. Friction
  // (viscous 300 N s/m, Coulomb 40 N) and leakage are in the plant, not in Kv (see the tolerances).
  plant::PlantParams p = plant::default_plant_params();
  p.sensors.ideal = true;
  const NominalModel model(p);
  LinearTuning incremental;
  incremental.incremental_velocity_gain = true;
  const LinearDesign paper = design_linear_controller(model, LinearTuning{});
  const LinearDesign slope = design_linear_controller(model, incremental);
  const auto mean_velocity = [&](double spool_m) {
    plant::SimulatedPlant sim(p, 0.05);
    double y0 = 0.0;
    for (int i = 0; i < 600; ++i) {  // 20 ms to settle, 40 ms averaged
      sim.apply_valve_command(spool_m);
      sim.advance();
      if (i == 199) y0 = sim.state()[plant::kPistonPosition];
    }
    return (sim.state()[plant::kPistonPosition] - y0) / 0.04;
  };
  const double x_b = p.valve.land_d.dual_gain_breakpoint_m;
  for (double sign : {1.0, -1.0}) {
    const bool extension = sign > 0;
    const double steady = mean_velocity(x_b * sign) / (x_b * sign);
    const double lo = 0.05e-3 * sign;
    const double hi = 0.14e-3 * sign;
    const double secant = (mean_velocity(hi) - mean_velocity(lo)) / (hi - lo);
    const double designed_paper =
        extension ? paper.extension_velocity_gain_1_s : paper.retraction_velocity_gain_1_s;
    const double designed_slope =
        extension ? slope.extension_velocity_gain_1_s : slope.retraction_velocity_gain_1_s;
    std::printf(
        "velocity gain %s: plant v(x_b)/x_b %.1f 1/s, Eq. 39 design %.1f; plant secant %.1f 1/s, "
        "incremental design %.1f\n",
        extension ? "extension" : "retraction", steady, designed_paper, secant, designed_slope);
    // The plant's v(x)/x runs 2-4% above the land model's at the breakpoint (measured 506.9
    // vs 489.1 extension, 500.6 vs 491.9 retraction): its steady velocity sits a constant
    // ~2.6 mm/s above the frictionless model's over the linear region (the secants below agree
    // within 1%), an offset a secant from the origin sees and a slope does not.
    EXPECT_NEAR(steady / designed_paper, 1.0, 0.04);
    EXPECT_NEAR(secant / designed_slope, 1.0, 0.03);
  }
  // The overlap makes the secant from the origin the smaller gain: Kp and Ka scale with 1/Kv.
  EXPECT_LT(paper.velocity_gain_1_s, slope.velocity_gain_1_s);
  EXPECT_NEAR(paper.proportional_gain / slope.proportional_gain,
              slope.velocity_gain_1_s / paper.velocity_gain_1_s, 1e-9);
}

TEST(LinearControllerDesign, MarginsWithValveDelayAndHold) {
  const plant::PlantParams p = plant::default_plant_params();
  const NominalModel model(p);
  const LinearDesign d = design_linear_controller(model, LinearTuning{});
  LinearisedLoop l = linearised_loop(p, d);

  l.valve = false;
  const Margins bare = margins([&](double w) { return l.outer(w); });
  l.valve = true;
  const Margins outer = margins([&](double w) { return l.outer(w); });
  const Margins input = margins([&](double w) { return l.at_input(w); });
  const Margins inner = margins([&](double w) { return l.inner(w); });
  const auto print = [](const char* name, const Margins& m) {
    std::printf("%-40s PM %6.2f deg at %6.1f rad/s, GM %6.2f dB at %7.1f rad/s\n", name,
                m.phase_margin_deg, m.crossover_rad_s, m.gain_margin_dB, m.phase_crossover_rad_s);
  };
  print("outer loop, no valve (design model):", bare);
  print("outer loop, valve + delay + ZOH:", outer);
  print("at the valve command, valve + delay + ZOH:", input);
  print("acceleration loop alone, valve + ...:", inner);

  // Without the valve the numbers are the design's: 60 deg, 2 z' wn / (Kp Kv) (~11.8 dB).
  EXPECT_NEAR(bare.phase_margin_deg, 60.0, 0.05);
  EXPECT_NEAR(bare.crossover_rad_s, d.crossover_rad_s, 1e-3 * d.crossover_rad_s);
  EXPECT_NEAR(bare.gain_margin_dB, d.gain_margin_dB(), 0.02);
  // The valve (200 Hz, zeta 0.7), its delay (0.2 ms, parameters.hpp) and the 100 us hold lag
  // the crossover by ~11 deg, and cut the gain there, which moves the crossover down and gives
  // some back: 53.5-54 deg expected, asserted within +/-2 deg of 53.5; the gain margin barely
  // moves (the phase crossover stays near wn).
  EXPECT_NEAR(outer.phase_margin_deg, 53.5, 2.0);
  EXPECT_NEAR(outer.gain_margin_dB, 11.7, 0.5);
  // Broken at the valve command the acceleration feedback dominates above wn: the loop is
  // stable but with less margin there (the valve's lag acts on Ka s^2 directly).
  EXPECT_GT(input.phase_margin_deg, 20.0);
  EXPECT_GT(input.gain_margin_dB, 4.0);
  EXPECT_GT(inner.phase_margin_deg, 15.0);
  EXPECT_GT(inner.gain_margin_dB, 3.0);
}

TEST(LinearControllerClosedLoop, FourMillimetreStepAsTheLinearModelPredicts) {
  constexpr double kStart = 0.048;
  constexpr double kStep = 0.004;
  constexpr double kStepTime = 0.01;
  const plant::PlantParams p = plant::default_plant_params();
  const NominalModel model(p);
  const LinearDesign d = design_linear_controller(model, LinearTuning{});
  LinearisedLoop l = linearised_loop(p, d);

  const testing::StepMetrics predicted =
      testing::step_metrics(linear_step_response(l, kStep, 0.3), 0.0, kStep);
  l.valve = false;
  const testing::StepMetrics bare =
      testing::step_metrics(linear_step_response(l, kStep, 0.3), 0.0, kStep);

  testing::LoopConfig config;
  config.tuning.controller = ControllerKind::kLinear;
  config.plant.sensors.noise_enabled = true;  // Table 4 sensors with their noise, seeded
  config.start_position_m = kStart;
  config.duration_s = 0.3;
  config.setpoint = [](double t) { return t < kStepTime ? kStart : kStart + kStep; };
  const testing::LoopTrace trace = run_loop(config);
  testing::StepMetrics measured = testing::step_metrics(trace, kStart, kStep);
  measured.settling_time_s -= kStepTime;

  std::printf(
      "4 mm step, linear model without valve: rise %.1f ms, settle %.1f ms, overshoot %.1f%%\n",
      bare.rise_time_s * 1e3, bare.settling_time_s * 1e3, bare.overshoot_pct);
  std::printf(
      "4 mm step, linear model with valve:    rise %.1f ms, settle %.1f ms, overshoot %.1f%%\n",
      predicted.rise_time_s * 1e3, predicted.settling_time_s * 1e3, predicted.overshoot_pct);
  std::printf(
      "4 mm step, simulated plant (77 kg):    rise %.1f ms, settle %.1f ms, overshoot %.1f%%, "
      "final p-p %.1f um\n",
      measured.rise_time_s * 1e3, measured.settling_time_s * 1e3, measured.overshoot_pct,
      measured.final_peak_to_peak_m * 1e6);
  // Stable, settled, no limit cycle.
  EXPECT_LT(measured.settling_time_s, 0.1);
  EXPECT_LT(measured.final_peak_to_peak_m, 5e-6);
  // Overshoot as predicted, within 4 points: the plant adds what the linear model leaves out
  // (spool rate limit, body-orifice saturation at the 4 mm step's ~0.55 mm spool, overlap,
  // friction, estimator dynamics).
  EXPECT_NEAR(measured.overshoot_pct, predicted.overshoot_pct, 4.0);
}

TEST(LinearController, DualGainCompensation) {
  const double xb = 0.15e-3;
  EXPECT_DOUBLE_EQ(dual_gain_compensation(0.1e-3, xb, 2.5), 0.1e-3);
  EXPECT_DOUBLE_EQ(dual_gain_compensation(-xb, xb, 2.5), -xb);
  EXPECT_DOUBLE_EQ(dual_gain_compensation(0.4e-3, xb, 2.5), xb + 0.25e-3 / 2.5);
  EXPECT_DOUBLE_EQ(dual_gain_compensation(-0.4e-3, xb, 2.5), -(xb + 0.25e-3 / 2.5));
  // With it the land area seen by the loop grows with the one slope w1 beyond the breakpoint.
  const NominalModel model(plant::default_plant_params());
  const plant::SpoolLand& land = model.land_d();
  const double w1 = land.params().area_gradient_m2_m;
  for (double q : {0.2e-3, 0.5e-3, 1.0e-3}) {
    const double area = land.edge_area_m2(dual_gain_compensation(q, xb, land.params().gain_ratio));
    EXPECT_NEAR(area, w1 * (q - land.params().overlap_m), 1e-15);
  }
  // The controller applies it and reports the region and saturation.
  LinearController linear(model, LinearTuning{});
  const double kp = linear.design().proportional_gain;
  const plant::SensorFrame frame;
  LinearOutput out = linear.step(frame, {0.05, 0.0, 0.0}, {0.05 + 1e-3, 0, 0, 0}, 1e-4);
  EXPECT_NEAR(out.loop_demand_m, kp * 1e-3, 1e-15);
  EXPECT_TRUE(out.dual_gain_region);
  EXPECT_FALSE(out.spool_saturated);
  EXPECT_NEAR(out.spool_demand_m, xb + (kp * 1e-3 - xb) / 2.5, 1e-15);
  out = linear.step(frame, {0.05, 0.0, 0.0}, {0.05 - 10e-3, 0, 0, 0}, 1e-4);
  EXPECT_TRUE(out.spool_saturated);
  EXPECT_DOUBLE_EQ(out.spool_demand_m, -model.spool_range_m());
  // Acceleration feedback opposes the measured acceleration.
  out = linear.step(frame, {0.05, 0.0, 10.0}, {0.05, 0, 0, 0}, 1e-4);
  EXPECT_NEAR(out.spool_demand_m, -linear.design().acceleration_gain_s2 * 10.0, 1e-15);
}

TEST(LinearTuning, RejectionNamesFieldValueAndRange) {
  EXPECT_EQ(validation_message(LinearTuning{}), "");
  LinearTuning t;
  t.damping_ratio = 5.0;
  EXPECT_NE(validation_message(t).find("damping_ratio = 5 is outside the allowed range [0.1, 2]"),
            std::string::npos)
      << validation_message(t);
  t = LinearTuning{};
  t.phase_margin_rad = 0.0;
  EXPECT_NE(validation_message(t).find("phase_margin_rad = 0 is outside the allowed range [0.174"),
            std::string::npos)
      << validation_message(t);
  t.damping_ratio = NAN;
  EXPECT_NE(validation_message(t).find("damping_ratio = nan"), std::string::npos)
      << validation_message(t);
  const NominalModel model(plant::default_plant_params());
  EXPECT_THROW(LinearController(model, t), config::ConfigError);
  LinearController linear(model, LinearTuning{});
  EXPECT_THROW(linear.set_tuning(t), config::ConfigError);
  EXPECT_DOUBLE_EQ(linear.tuning().damping_ratio, 0.7);
}

TEST(LinearController, RetuneSlewsAndStepAllocatesNothing) {
  const NominalModel model(plant::default_plant_params());
  LinearController linear(model, LinearTuning{});
  const double kp_60 = linear.design().proportional_gain;
  LinearTuning slower;
  slower.phase_margin_rad = 70.0 * kDeg;
  linear.set_tuning(slower);
  const double kp_70 = linear.design().proportional_gain;
  EXPECT_LT(kp_70, kp_60);
  const plant::SensorFrame frame;
  testing::AllocationCounter counter;
  double previous = kp_60 * 1e-4;
  double largest_change = 0.0;
  for (int i = 0; i < 2000; ++i) {
    // A constant 0.1 mm error: the spool demand moves only as fast as the gain slews.
    const LinearOutput out = linear.step(frame, {0.05, 0.0, 0.0}, {0.05 + 1e-4, 0, 0, 0}, 1e-4);
    largest_change = std::max(largest_change, std::abs(out.spool_demand_m - previous));
    previous = out.spool_demand_m;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_NEAR(previous, kp_70 * 1e-4, 1e-7 * kp_70 * 1e-4);
  // One period of the 10 ms slew moves 1% of the gain step.
  EXPECT_LT(largest_change, 0.011 * (kp_60 - kp_70) * 1e-4);
}

}  // namespace
}  // namespace isa::control
