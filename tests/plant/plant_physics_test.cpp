// Whole-plant physics (Eq. 1-8): calibration targets, load holding, relief valves, end stops,
// friction breakaway, volume balance, determinism and stability.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "isa/plant/parameters.hpp"
#include "isa/plant/simulated_plant.hpp"

namespace isa::plant {
namespace {

// Runs `periods` control periods, calling `each` after every one.
void run(SimulatedPlant& plant, long periods,
         const std::function<void(const SimulatedPlant&)>& each = {}) {
  for (long i = 0; i < periods; ++i) {
    plant.advance();
    if (each) each(plant);
  }
}

long periods_for(double seconds) {
  return std::lround(seconds / 100e-6);
}

double bisect(double lo, double hi, const std::function<double(double)>& f) {
  // f(lo) and f(hi) have opposite signs.
  const bool rising = f(hi) > f(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) > 0.0) == rising ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(PlantPhysics, NoLoadFullSpoolVelocityIs450mmPerSecondBothWays) {
  const PlantParams params = default_plant_params();
  SimulatedPlant extend(params, 0.005);
  extend.apply_valve_command(params.valve.spool_range_m);
  run(extend, periods_for(0.080));
  const double v_extend = extend.state()[kPistonVelocity];
  EXPECT_NEAR(v_extend, 0.450, 0.05 * 0.450);

  SimulatedPlant retract(params, 0.095);
  retract.apply_valve_command(-params.valve.spool_range_m);
  run(retract, periods_for(0.080));
  const double v_retract = retract.state()[kPistonVelocity];
  EXPECT_LT(v_retract, 0.0);
  // Matched-velocity cut: retraction at the opposite spool matches extension within 5%.
  EXPECT_NEAR(-v_retract / v_extend, 1.0, 0.05);
}

// Quasi-static drift of a piston held by a centred spool against force F: the chamber
// pressures are set by leakage flows balancing the piston's displacement flow, and the
// piston force balances F plus sliding friction (Eq. 6). Solved here independently of the
// plant's integrator, from its land and orifice laws.
double expected_leakage_drift_m_s(const PlantModel& model, double force_N) {
  const PlantParams& p = model.params();
  const double ps = p.fluid.supply_pressure_Pa;
  const double pr = p.fluid.return_pressure_Pa;
  const double a1 = model.piston_area_m2();
  const double a2 = model.annulus_area_m2();
  const auto inflow1 = [&](double p1) {
    return model.orifice().flow_m3_s(model.land_d().area_m2(0.0), ps - p1) -
           model.orifice().flow_m3_s(model.land_c().area_m2(0.0), p1 - pr);
  };
  const auto inflow2 = [&](double p2) {
    return model.orifice().flow_m3_s(model.land_b().area_m2(0.0), ps - p2) -
           model.orifice().flow_m3_s(model.land_a().area_m2(0.0), p2 - pr);
  };
  // For a drift velocity v (negative: pushed in), chamber 1 must pass A1 v and chamber 2
  // -A2 v; the residual force balance picks v.
  const auto residual = [&](double v) {
    const double p1 = bisect(pr, 300e5, [&](double p) { return inflow1(p) - a1 * v; });
    const double p2 = bisect(0.0, ps, [&](double p) { return inflow2(p) + a2 * v; });
    return p1 * a1 - p2 * a2 - force_N - model.friction().sliding_force_N(v);
  };
  return bisect(-1e-2, -1e-9, residual);
}

TEST(PlantPhysics, CentredSpoolHoldsForceBelowReliefWithLeakageDrift) {
  const PlantParams params = default_plant_params();
  SimulatedPlant plant(params, 0.050);
  const double force = 5000.0;  // below 220 bar x A1 = 7.99 kN
  plant.set_external_force(force);
  run(plant, periods_for(1.0));  // compression transient
  const double y0 = plant.state()[kPistonPosition];
  run(plant, periods_for(1.0));
  const double drift = (plant.state()[kPistonPosition] - y0) / 1.0;
  const double expected = expected_leakage_drift_m_s(plant.model(), force);
  EXPECT_LT(drift, 0.0);
  EXPECT_NEAR(drift, expected, 0.10 * std::abs(expected));
  EXPECT_LT(plant.state()[kChamberPressure1], params.relief.cracking_pressure_Pa);
  // It holds: the drift is slow (well under 1 mm/s).
  EXPECT_LT(std::abs(drift), 1e-3);
}

TEST(PlantPhysics, ForceAboveReliefSettingYieldsWithChamber1CappedNear220Bar) {
  // A light load, so the yield reaches its quasi-static speed within the stroke.
  PlantParams params = default_plant_params();
  params.load.mass_kg = 10.0;
  SimulatedPlant plant(params, 0.095);
  const double crack = params.relief.cracking_pressure_Pa;
  const double a1 = plant.model().piston_area_m2();
  const double force = 8500.0;  // 220 bar x A1 = 7.99 kN
  ASSERT_GT(force, crack * a1);
  plant.set_external_force(force);
  double p1_max = 0.0;
  run(plant, periods_for(0.080),
      [&](const SimulatedPlant& p) { p1_max = std::max(p1_max, p.state()[kChamberPressure1]); });
  const double v = plant.state()[kPistonVelocity];
  // Quasi-static yield: F = (P_crack + A1 u / k) A1 + Fc + sigma u (chamber 2 cavitates).
  const double k = params.relief.flow_gain_m3_s_Pa;
  const double cav_force = params.fluid.cavitation_pressure_Pa * plant.model().annulus_area_m2();
  const double u = (force - params.friction.coulomb_N - crack * a1 + cav_force) /
                   (a1 * a1 / k + params.friction.viscous_N_s_m);
  EXPECT_NEAR(-v, u, 0.10 * u);
  EXPECT_GT(plant.state()[kChamberPressure1], crack);
  EXPECT_LT(p1_max, 1.05 * crack);  // the relief caps it within its 5% override
  EXPECT_LE(plant.state()[kChamberPressure2], 1.01 * params.fluid.cavitation_pressure_Pa);
}

struct StopCase {
  bool compliance;
  double spool_sign;
};

class EndStops : public ::testing::TestWithParam<StopCase> {};

TEST_P(EndStops, HoldAtFullSpeedWithoutTunnelling) {
  PlantParams params = default_plant_params();
  params.load.compliance.enabled = GetParam().compliance;
  const double sign = GetParam().spool_sign;
  const double stroke = params.geometry.stroke_m;
  SimulatedPlant plant(params, sign > 0.0 ? 0.070 : 0.030);
  plant.apply_valve_command(sign * params.valve.spool_range_m);
  double peak_speed = 0.0;
  double worst_penetration = 0.0;
  // 0.5 s: the compliance scenario's load rings on its lightly damped spring for a while.
  run(plant, periods_for(0.5), [&](const SimulatedPlant& p) {
    const double y = p.state()[kPistonPosition];
    peak_speed = std::max(peak_speed, std::abs(p.state()[kPistonVelocity]));
    worst_penetration = std::max({worst_penetration, -y, y - stroke});
  });
  EXPECT_GT(peak_speed, 0.40);  // it hit the stop at (nearly) full speed
  EXPECT_LT(worst_penetration, 0.2e-3);
  const double y = plant.state()[kPistonPosition];
  const double rest = sign > 0.0 ? stroke : 0.0;
  EXPECT_NEAR(y, rest, 10e-6);  // stalled against the stop, static deflection only
  EXPECT_LT(std::abs(plant.state()[kPistonVelocity]), 1e-4);
  EXPECT_TRUE(plant.state().allFinite());
}

INSTANTIATE_TEST_SUITE_P(RigidAndCompliant, EndStops,
                         ::testing::Values(StopCase{false, 1.0}, StopCase{false, -1.0},
                                           StopCase{true, 1.0}, StopCase{true, -1.0}));

// A bare mass on the friction element (no hydraulics) under a force ramping slowly from zero
// to `peak_N` over one second, integrated finely in the test. Returns the applied force when
// the mass first moved more than `slip_m`, or NaN if it never did.
double force_at_slip(double peak_N, double slip_m) {
  const FrictionParams fp = default_plant_params().friction;
  const double mass = 1.0;  // light, so slip shows within a few newtons of the ramp
  const Friction friction(fp, mass);
  double x = 0.0, v = 0.0, z = 0.0;
  const double h = 1e-6;
  for (long i = 0; i < 1'000'000; ++i) {  // semi-implicit Euler, fine step
    const double force = peak_N * i * h;
    const Friction::Result f = friction.evaluate(v, z);
    v += h * (force - f.force_N) / mass;
    z = std::clamp(z + h * f.deflection_rate_m_s, -friction.max_deflection_m(),
                   friction.max_deflection_m());
    x += h * v;
    if (x > slip_m) return force;
  }
  return std::nan("");
}

TEST(Friction, BreaksAwayAtCoulombPlusStaticExcess) {
  const FrictionParams fp = default_plant_params().friction;
  const double breakaway = fp.coulomb_N + fp.static_excess_N;
  // Held below breakaway: a ramp to 97% never moves it beyond the presliding deflection.
  EXPECT_TRUE(std::isnan(force_at_slip(0.97 * breakaway, 1e-6)));
  // A ramp past it slips at Fc + Fs (within 2%: the ramp and the 0.6 um presliding travel).
  EXPECT_NEAR(force_at_slip(1.5 * breakaway, 5e-6), breakaway, 0.02 * breakaway);
}

TEST(Friction, SteadySlidingFollowsEquation6) {
  const FrictionParams fp = default_plant_params().friction;
  const Friction friction(fp, 77.0);
  for (const double v : {-0.3, -0.01, -1e-3, 2e-4, 5e-3, 0.45}) {
    const double z = std::copysign(friction.max_deflection_m(), v);  // fully deflected
    const double eq6 =
        fp.viscous_N_s_m * v +
        std::copysign(
            fp.coulomb_N + fp.static_excess_N * std::exp(-std::abs(v) / fp.stribeck_velocity_m_s),
            v);
    EXPECT_NEAR(friction.evaluate(v, z).force_N, eq6, 1e-9) << "v = " << v;
    EXPECT_NEAR(friction.sliding_force_N(v), eq6, 1e-9);
  }
}

TEST(PlantPhysics, IntegratedFlowsMatchChamberVolumeAndPressureChanges) {
  const PlantParams params = default_plant_params();
  SimulatedPlant plant(params, 0.050);
  const StateVector x0 = plant.state();
  const PlantSignals s0 = plant.signals();
  const double beta = params.fluid.bulk_modulus_Pa;
  // Eq. (5) conserves oil mass: d/dt [V exp(P/beta)] = exp(P/beta) Q_in.
  const auto stored = [&](const StateVector& x, const PlantSignals& s, int chamber) {
    const double v = chamber == 1 ? s.chamber_volume_1_m3 : s.chamber_volume_2_m3;
    return v * std::exp(x[chamber == 1 ? kChamberPressure1 : kChamberPressure2] / beta);
  };
  double p_min = 1e12;
  double p_max = 0.0;
  double delivered_max = 0.0;
  double balance_error_max = 0.0;
  for (long i = 0; i < periods_for(0.3); ++i) {
    // 10 Hz sine at 15% spool: real motion, no cavitation, no relief.
    plant.apply_valve_command(0.15 * params.valve.spool_range_m *
                              std::sin(2.0 * M_PI * 10.0 * i * 100e-6));
    plant.advance();
    const StateVector& x = plant.state();
    const PlantSignals s = plant.signals();
    p_min = std::min({p_min, x[kChamberPressure1], x[kChamberPressure2]});
    p_max = std::max({p_max, x[kChamberPressure1], x[kChamberPressure2]});
    for (int chamber : {1, 2}) {
      const int oil = chamber == 1 ? kOilDelivered1 : kOilDelivered2;
      const double delivered = x[oil] - x0[oil];
      const double change = stored(x, s, chamber) - stored(x0, s0, chamber);
      delivered_max = std::max(delivered_max, std::abs(delivered));
      balance_error_max = std::max(balance_error_max, std::abs(change - delivered));
    }
  }
  ASSERT_GT(p_min, 2.0 * params.fluid.cavitation_pressure_Pa);
  ASSERT_LT(p_max, params.relief.cracking_pressure_Pa);
  EXPECT_GT(delivered_max, 2e-7);  // the test moved real oil (0.2 cm^3: 0.6 mm of stroke)
  EXPECT_LT(balance_error_max, 1e-6 * delivered_max);
}

TEST(PlantPhysics, SameCommandsGiveIdenticalStates) {
  PlantParams params = default_plant_params();
  params.sensors.noise_enabled = true;
  SimulatedPlant a(params, 0.04);
  SimulatedPlant b(params, 0.04);
  for (int i = 0; i < 3000; ++i) {
    const double u = 0.6e-3 * std::sin(i * 0.01) * (i % 700 < 350 ? 1.0 : -0.3);
    a.apply_valve_command(u);
    b.apply_valve_command(u);
    a.advance();
    b.advance();
  }
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.sensor_frame().chamber_pressure_1_Pa, b.sensor_frame().chamber_pressure_1_Pa);
}

TEST(PlantPhysics, ValveFollowsSecondOrderWithDelayAndRateLimit) {
  const PlantParams params = default_plant_params();
  SimulatedPlant plant(params, 0.05);
  const double step = 0.05e-3;  // small: stays below the rate limit
  plant.apply_valve_command(step);
  // Transport delay: the spool does not move for delay / period periods (2 at 0.2 ms).
  const long delay_periods =
      std::lround(params.valve.delay_s / params.integration.control_period_s);
  ASSERT_GE(delay_periods, 1);
  run(plant, delay_periods);
  EXPECT_EQ(plant.state()[kSpoolPosition], 0.0);
  run(plant, 150);
  EXPECT_NEAR(plant.state()[kSpoolPosition], step, 0.01 * step);
  // A full-range reversal is rate limited: 1.2 mm at 0.15 m/s takes >= 8 ms.
  SimulatedPlant fast(params, 0.05);
  fast.apply_valve_command(-params.valve.spool_range_m);
  run(fast, 100);
  fast.apply_valve_command(params.valve.spool_range_m);
  double max_rate = 0.0;
  run(fast, 200, [&](const SimulatedPlant& p) {
    max_rate = std::max(max_rate, std::abs(p.state()[kSpoolVelocity]));
  });
  EXPECT_LE(max_rate, params.valve.rate_limit_m_s * (1.0 + 1e-12));
  EXPECT_GT(max_rate, 0.99 * params.valve.rate_limit_m_s);
}

}  // namespace
}  // namespace isa::plant
