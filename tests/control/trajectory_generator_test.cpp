// Constrained trajectory generator: limits over seeded random moves and re-targets, time
// optimality against an independent closed-form reference, the Table 6 acceleration limits,
// the series filter, validation and no allocation.
#include "isa/control/trajectory_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "allocation_counter.hpp"

namespace isa::control {
namespace {

constexpr double kTick = 1e-4;  // 10 kHz
constexpr int kSubsteps = 10;
constexpr double kStroke = 0.1;

// Time-optimal rest-to-rest duration with symmetric limits v, a, j (the seven-segment
// profile, some segments possibly empty), independent of the generator:
//  - t_v, the time to reach v from rest: v/a + a/j if v j >= a^2 (a is reached), else
//    2 sqrt(v/j); the distance covered meanwhile is v t_v / 2, so the cruise needs D >= v t_v;
//  - otherwise the peak velocity v_p < v: with a reached (needs v j >= a^2 and D >= 2 a^3/j^2)
//    D = v_p (v_p/a + a/j), else jerk only, D = 2 v_p^(3/2) / sqrt(j).
double optimal_duration_s(double distance_m, double v, double a, double j) {
  const double d = std::abs(distance_m);
  const bool reaches_a = v * j >= a * a;
  const double t_v = reaches_a ? v / a + a / j : 2.0 * std::sqrt(v / j);
  if (d >= v * t_v) return t_v + d / v;
  if (reaches_a && d >= 2.0 * a * a * a / (j * j)) {
    const double vp = 0.5 * a * (-a / j + std::sqrt(a * a / (j * j) + 4.0 * d / a));
    return 2.0 * (vp / a + a / j);
  }
  return 4.0 * std::cbrt(d / (2.0 * j));
}

TEST(TrajectoryOptimum, ClosedFormReproducesTheReferenceDurations) {
  EXPECT_NEAR(optimal_duration_s(0.080, 0.45, 30.0, 2000.0), 0.2078, 1e-3);
  EXPECT_NEAR(optimal_duration_s(0.030, 0.45, 30.0, 2000.0), 0.0967, 1e-3);
  EXPECT_NEAR(optimal_duration_s(0.001, 0.45, 30.0, 2000.0), 0.0252, 1e-3);
  // Continuity across the case boundaries (a reached / v reached).
  EXPECT_NEAR(optimal_duration_s(2.0 * 20 * 20 * 20 / 4e6 * (1 + 1e-9), 0.45, 20.0, 2000.0),
              optimal_duration_s(2.0 * 20 * 20 * 20 / 4e6 * (1 - 1e-9), 0.45, 20.0, 2000.0), 1e-9);
  const double t_v = 0.45 / 20.0 + 20.0 / 2000.0;
  EXPECT_NEAR(optimal_duration_s(0.45 * t_v * (1 + 1e-9), 0.45, 20.0, 2000.0),
              optimal_duration_s(0.45 * t_v * (1 - 1e-9), 0.45, 20.0, 2000.0), 1e-9);
}

// Largest excess beyond each limit, normalised by the limit (0 when within).
struct Excess {
  double velocity = 0.0, acceleration = 0.0, jerk = 0.0;
  void add(const Demand& s, const MotionLimits& l) {
    velocity = std::max({velocity, s.velocity_m_s / l.max_velocity_m_s - 1.0,
                         s.velocity_m_s / l.min_velocity_m_s - 1.0});
    acceleration = std::max({acceleration, s.acceleration_m_s2 / l.max_acceleration_m_s2 - 1.0,
                             s.acceleration_m_s2 / l.min_acceleration_m_s2 - 1.0});
    jerk = std::max(jerk, std::abs(s.jerk_m_s3) / l.jerk_m_s3 - 1.0);
  }
  void merge(const Excess& o) {
    velocity = std::max(velocity, o.velocity);
    acceleration = std::max(acceleration, o.acceleration);
    jerk = std::max(jerk, o.jerk);
  }
};

// Finished: within 0.1% of the move's distance and at rest (|v| <= 0.1% of the velocity
// limit, |a| <= 1% of the acceleration limit).
bool finished(const Demand& s, double target, double distance, const MotionLimits& l) {
  return std::abs(s.position_m - target) <= 1e-3 * std::abs(distance) &&
         std::abs(s.velocity_m_s) <= 1e-3 * l.max_velocity_m_s &&
         std::abs(s.acceleration_m_s2) <= 1e-2 * l.max_acceleration_m_s2;
}

struct Move {
  double start_m, target_m;
  double retarget_s;  // < 0: none
  double second_target_m;
};

struct MoveResult {
  Excess excess;
  double finish_s = -1.0;  // of the last target, measured from the start
};

MoveResult run_move(const Move& move, const MotionLimits& limits,
                    int refinement = ZanasiMorselliGenerator::kDefaultSwitchRefinement) {
  ZanasiMorselliGenerator gen(refinement);
  gen.reset(Demand{move.start_m, 0.0, 0.0, 0.0});
  MoveResult result;
  double target = move.target_m;
  double distance = move.target_m - move.start_m;
  const long ticks = 20000;  // 2 s
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * kTick;
    if (move.retarget_s >= 0.0 && t >= move.retarget_s && target != move.second_target_m) {
      target = move.second_target_m;
      distance = target - gen.state().position_m;
    }
    for (int i = 0; i < kSubsteps; ++i) {
      result.excess.add(gen.substep(target, limits, kTick / kSubsteps), limits);
    }
    const bool last_target = move.retarget_s < 0.0 || target == move.second_target_m;
    if (last_target && distance != 0.0 && finished(gen.state(), target, distance, limits)) {
      result.finish_s = t + kTick;
      break;
    }
  }
  return result;
}

struct RandomMovesSummary {
  Excess worst;
  double worst_timing = -1.0, worst_timing_distance = 0.0, mean_timing = 0.0;
  int timed = 0, retargeted = 0, unfinished = 0;
};

// 1000 seeded moves over four limit sets: the paper's (v j = a^2), one where a is held at its
// limit (v j > a^2), one where it is never reached (v j < a^2), and an asymmetric one. 30% are
// re-targeted at a random time during the move. Timing is compared with the optimum for the
// symmetric sets' rest-to-rest moves.
RandomMovesSummary random_moves(int refinement) {
  const std::vector<MotionLimits> limit_sets = {
      {0.45, -0.45, 30.0, -30.0, 2000.0},
      {0.45, -0.45, 20.0, -20.0, 2000.0},
      {0.20, -0.20, 40.0, -40.0, 2000.0},
      {0.45, -0.30, 30.0, -15.0, 2000.0},
  };
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> position(0.0, kStroke);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  RandomMovesSummary sum;
  for (int n = 0; n < 1000; ++n) {
    const MotionLimits& limits = limit_sets[n % limit_sets.size()];
    Move move{position(rng), position(rng), -1.0, 0.0};
    const bool symmetric = limits.min_velocity_m_s == -limits.max_velocity_m_s &&
                           limits.min_acceleration_m_s2 == -limits.max_acceleration_m_s2;
    const double optimum = optimal_duration_s(move.target_m - move.start_m, limits.max_velocity_m_s,
                                              limits.max_acceleration_m_s2, limits.jerk_m_s3);
    if (unit(rng) < 0.3) {
      move.retarget_s = unit(rng) * optimum;
      move.second_target_m = position(rng);
      ++sum.retargeted;
    }
    const MoveResult r = run_move(move, limits, refinement);
    sum.worst.merge(r.excess);
    if (r.finish_s < 0.0) {
      ++sum.unfinished;
      continue;
    }
    if (move.retarget_s < 0.0 && symmetric) {
      const double timing = (r.finish_s - optimum) / optimum;
      sum.mean_timing += timing / 1000.0;
      ++sum.timed;
      if (timing > sum.worst_timing) {
        sum.worst_timing = timing;
        sum.worst_timing_distance = move.target_m - move.start_m;
      }
    }
  }
  sum.mean_timing *= 1000.0 / sum.timed;
  std::printf(
      "switch refinement %d: 1000 moves (%d re-targeted): max normalised excess velocity %.2e, "
      "acceleration %.2e, jerk %.2e\n",
      refinement, sum.retargeted, sum.worst.velocity, sum.worst.acceleration, sum.worst.jerk);
  std::printf(
      "  %d rest-to-rest moves vs the time optimum: mean %+.2f%%, worst %+.2f%% (distance %.2f "
      "mm); "
      "unfinished %d\n",
      sum.timed, 100.0 * sum.mean_timing, 100.0 * sum.worst_timing, sum.worst_timing_distance * 1e3,
      sum.unfinished);
  return sum;
}

TEST(ZanasiMorselliGenerator, RandomMovesKeepTheLimitsAndAreTimeOptimal) {
  const RandomMovesSummary sum = random_moves(ZanasiMorselliGenerator::kDefaultSwitchRefinement);
  // Discretisation tolerance: with the switching instants located, the velocity passes its
  // limit only by rounding and the 10 us / 2^10 location error (~1e-5 relative); the
  // acceleration chatters along its limit by U h = 0.02 m/s^2 (1.3e-3 of the 15 m/s^2 limit).
  // Asserted at 1e-4 and 2e-3. The jerk is +/-U exactly.
  EXPECT_LT(sum.worst.velocity, 1e-4);
  EXPECT_LT(sum.worst.acceleration, 2e-3);
  EXPECT_LE(sum.worst.jerk, 1e-12);
  EXPECT_EQ(sum.unfinished, 0);
  EXPECT_LT(sum.worst_timing, 0.03);
  EXPECT_GT(sum.timed, 400);
}

TEST(ZanasiMorselliGenerator, PlainSubsteppingForComparison) {
  // The law held over whole 10 us sub-steps (zanasi-morselli.md "Discrete time"), same moves:
  // the limits are passed by about one sub-step's worth (a h, U h) and a late switch leaves a
  // corrective tail at the end of the move. Printed for the record; bounds asserted loosely.
  const RandomMovesSummary sum = random_moves(0);
  EXPECT_LT(sum.worst.velocity, 5e-3);
  EXPECT_LT(sum.worst.acceleration, 5e-3);
  EXPECT_EQ(sum.unfinished, 0);
}

TEST(ZanasiMorselliGenerator, ReferenceMovesFinishNearTheOptimum) {
  const MotionLimits limits{0.45, -0.45, 30.0, -30.0, 2000.0};
  for (double distance : {0.080, 0.030, 0.001}) {
    const MoveResult r = run_move({0.01, 0.01 + distance, -1.0, 0.0}, limits);
    const double optimum = optimal_duration_s(distance, 0.45, 30.0, 2000.0);
    std::printf("%4.0f mm: finished %.4f s, optimum %.4f s (%+.2f%%)\n", distance * 1e3, r.finish_s,
                optimum, 100.0 * (r.finish_s - optimum) / optimum);
    EXPECT_NEAR(r.finish_s, optimum, 0.03 * optimum);
  }
}

TEST(ZanasiMorselliGenerator, ReverseAtFullSpeedWithinTheLimits) {
  // Cruising at +0.45 m/s towards 90 mm, the target jumps behind to 10 mm: the generator
  // brakes and reverses with jerk, acceleration and velocity within their limits and does not
  // overshoot the new target.
  const MotionLimits limits{0.45, -0.45, 30.0, -30.0, 2000.0};
  ZanasiMorselliGenerator gen;
  gen.reset(Demand{0.005, 0.0, 0.0, 0.0});
  Excess excess;
  double lowest = 1.0;
  bool reversed = false;
  for (int k = 0; k < 6000; ++k) {
    const double target = k < 1000 ? 0.090 : 0.010;
    for (int i = 0; i < kSubsteps; ++i)
      excess.add(gen.substep(target, limits, kTick / kSubsteps), limits);
    if (k == 999) {
      EXPECT_NEAR(gen.state().velocity_m_s, 0.45, 1e-3);
    }
    if (k >= 1000) lowest = std::min(lowest, gen.state().position_m);
    if (gen.state().velocity_m_s < -0.44) reversed = true;
  }
  EXPECT_TRUE(reversed);
  EXPECT_LT(excess.velocity, 5e-3);
  EXPECT_LT(excess.acceleration, 5e-3);
  EXPECT_GT(lowest, 0.010 - 1e-6);
  EXPECT_NEAR(gen.state().position_m, 0.010, 1e-6);
}

// Table 6, recomputed here from the parameters.
struct Table6 {
  double a_max, a_min;
};
Table6 table6(const NominalModel& model, double v, double ps, double pr) {
  const double a1 = model.piston_area_m2(), a2 = model.annulus_area_m2(), m = model.mass_kg();
  const double kv = model.flow_constant(), full = model.spool_range_m();
  if (v >= 0.0) {
    const double p1 = ps - std::pow(v * a1 / (kv * model.land_d().area_m2(full)), 2);
    const double p2 = pr + std::pow(v * a2 / (kv * model.land_a().area_m2(full)), 2);
    return {(p1 * a1 - p2 * a2) / m, -(ps * a2 - pr * a1) / m};
  }
  const double p2 = ps - std::pow(v * a2 / (kv * model.land_b().area_m2(full)), 2);
  const double p1 = pr + std::pow(v * a1 / (kv * model.land_c().area_m2(full)), 2);
  return {(ps * a1 - pr * a2) / m, (p1 * a1 - p2 * a2) / m};
}

TEST(ConstrainedTrajectoryGenerator, AccelerationLimitsFromThePressures) {
  const NominalModel model(plant::default_plant_params());
  const ConstrainedTrajectoryGenerator gen(model, {});
  // At rest: the full supply on one side, return on the other (7261 N / 77 kg, 4964 N / 77 kg).
  MotionLimits l = gen.limits(0.0, 200e5, 1e5);
  std::printf("Table 6 limits at rest: %+.1f / %+.1f m/s^2\n", l.max_acceleration_m_s2,
              l.min_acceleration_m_s2);
  EXPECT_NEAR(l.max_acceleration_m_s2, (200e5 * 363.05e-6 - 1e5 * 249.95e-6) / 77.0, 0.05);
  EXPECT_NEAR(l.min_acceleration_m_s2, -(200e5 * 249.95e-6 - 1e5 * 363.05e-6) / 77.0, 0.05);
  EXPECT_DOUBLE_EQ(l.max_velocity_m_s, 0.45);
  EXPECT_DOUBLE_EQ(l.min_velocity_m_s, -0.45);
  EXPECT_DOUBLE_EQ(l.jerk_m_s3, 2000.0);
  // Continuous through v = 0.
  const MotionLimits up = gen.limits(1e-9, 200e5, 1e5), down = gen.limits(-1e-9, 200e5, 1e5);
  EXPECT_NEAR(up.max_acceleration_m_s2, down.max_acceleration_m_s2, 1e-6);
  EXPECT_NEAR(up.min_acceleration_m_s2, down.min_acceleration_m_s2, 1e-6);
  // Moving, the chamber feeding the motion loses pressure across its land.
  for (double v : {0.1, 0.3, 0.44, -0.1, -0.3, -0.44}) {
    l = gen.limits(v, 200e5, 1e5);
    const Table6 want = table6(model, v, 200e5, 1e5);
    std::printf("  v %+.2f m/s: %+6.1f / %+6.1f m/s^2\n", v, l.max_acceleration_m_s2,
                l.min_acceleration_m_s2);
    EXPECT_NEAR(l.max_acceleration_m_s2, want.a_max, 1e-9);
    EXPECT_NEAR(l.min_acceleration_m_s2, want.a_min, 1e-9);
  }
  // Near the no-load maximum velocity the accelerating limit collapses to the floor.
  l = gen.limits(0.6, 200e5, 1e5);
  EXPECT_DOUBLE_EQ(l.max_acceleration_m_s2, 1.0);
  // Supply lost: both limits at the floor, never zero or of the wrong sign.
  l = gen.limits(0.0, 1e5, 1e5);
  EXPECT_DOUBLE_EQ(l.max_acceleration_m_s2, 1.0);
  EXPECT_DOUBLE_EQ(l.min_acceleration_m_s2, -1.0);
  // A non-finite reading falls back to the nominal pressures; an absurd one is capped.
  EXPECT_DOUBLE_EQ(gen.limits(0.2, NAN, NAN).max_acceleration_m_s2,
                   gen.limits(0.2, 200e5, 1e5).max_acceleration_m_s2);
  EXPECT_DOUBLE_EQ(gen.limits(0.0, 1e12, 1e5).max_acceleration_m_s2, 200.0);
}

TEST(ConstrainedTrajectoryGenerator, PressureLimitedMoveAndSeriesFilter) {
  // 80 mm out and back with the live (nominal) pressures, re-targeted mid-way back. Before the
  // filter the generator keeps the limits of its own velocity; after it the demand does not
  // overshoot, stays within the generator's range, and its derivatives are consistent.
  const NominalModel model(plant::default_plant_params());
  ConstrainedTrajectoryGenerator gen(model, {});
  gen.reset(0.010);
  Excess excess;
  double peak_velocity = 0.0, filtered_peak_velocity = 0.0, filtered_peak_acceleration = 0.0;
  double generator_peak_acceleration = 0.0, overshoot = 0.0, worst_consistency = 0.0;
  Demand previous = gen.output().demand;
  for (int k = 0; k < 8000; ++k) {
    const double target = k < 3000 ? 0.090 : (k < 4000 ? 0.020 : 0.050);
    const auto& out = gen.step(target, 200e5, 1e5, kTick);
    // Compare against the limits at the generator's velocity (recomputed by the test).
    const Table6 t6 = table6(model, out.generator.velocity_m_s, 200e5, 1e5);
    const MotionLimits live{0.45, -0.45, std::max(t6.a_max, 1.0), std::min(t6.a_min, -1.0), 2000.0};
    excess.add(out.generator, live);
    peak_velocity = std::max(peak_velocity, std::abs(out.generator.velocity_m_s));
    generator_peak_acceleration =
        std::max(generator_peak_acceleration, std::abs(out.generator.acceleration_m_s2));
    filtered_peak_velocity = std::max(filtered_peak_velocity, std::abs(out.demand.velocity_m_s));
    filtered_peak_acceleration =
        std::max(filtered_peak_acceleration, std::abs(out.demand.acceleration_m_s2));
    if (k < 3000) overshoot = std::max(overshoot, out.demand.position_m - 0.090);
    // Trapezoidal integration of each derivative over the tick gives the next quantity.
    const Demand& d = out.demand;
    worst_consistency =
        std::max({worst_consistency,
                  std::abs(d.position_m - previous.position_m -
                           0.5 * kTick * (d.velocity_m_s + previous.velocity_m_s)) /
                      (0.45 * kTick),
                  std::abs(d.velocity_m_s - previous.velocity_m_s -
                           0.5 * kTick * (d.acceleration_m_s2 + previous.acceleration_m_s2)) /
                      (30.0 * kTick)});
    previous = d;
  }
  std::printf(
      "pressure-limited: max excess v %.2e, a %.2e (vs live limits); peak v %.3f (filtered %.3f) "
      "m/s, "
      "peak a %.1f (filtered %.1f) m/s^2; overshoot %.2e m; consistency %.1e\n",
      excess.velocity, excess.acceleration, peak_velocity, filtered_peak_velocity,
      generator_peak_acceleration, filtered_peak_acceleration, overshoot, worst_consistency);
  // The accelerating limit falls with the velocity (2.7 m/s^2 at 0.45 m/s) each sub-step; the
  // generator follows it down within U h per sub-step.
  EXPECT_LT(excess.velocity, 5e-3);
  EXPECT_LT(excess.acceleration * 30.0, 0.05);  // < 0.05 m/s^2 above a live limit
  EXPECT_LE(excess.jerk, 1e-12);
  EXPECT_GT(peak_velocity, 0.44);
  EXPECT_LE(filtered_peak_velocity, peak_velocity + 1e-9);
  EXPECT_LE(filtered_peak_acceleration, generator_peak_acceleration + 1e-9);
  EXPECT_LT(overshoot, 1e-7);
  EXPECT_LT(worst_consistency, 1e-3);
  EXPECT_NEAR(gen.output().demand.position_m, 0.050, 1e-6);
}

TEST(ConstrainedTrajectoryGenerator, TargetClampedToTheStrokeAndBadInputHeld) {
  const NominalModel model(plant::default_plant_params());
  ConstrainedTrajectoryGenerator gen(model, {});
  gen.reset(0.05);
  EXPECT_DOUBLE_EQ(gen.step(0.5, 200e5, 1e5, kTick).target_m, 0.1);
  EXPECT_DOUBLE_EQ(gen.step(-0.5, 200e5, 1e5, kTick).target_m, 0.0);
  EXPECT_DOUBLE_EQ(gen.step(NAN, 200e5, 1e5, kTick).target_m, 0.0);
  const Demand before = gen.output().demand;
  EXPECT_EQ(gen.step(0.07, 200e5, 1e5, -1.0).demand.position_m, before.position_m);
}

TEST(ConstrainedTrajectoryGenerator, RejectionNamesFieldValueAndRange) {
  const NominalModel model(plant::default_plant_params());
  const auto message = [](const ConstrainedTrajectoryGenerator::Params& p) {
    try {
      p.validate();
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ConstrainedTrajectoryGenerator::Params p;
  EXPECT_EQ(message(p), "");
  p.jerk_limit_m_s3 = 0.0;
  EXPECT_NE(message(p).find("jerk_limit_m_s3 = 0 is outside the allowed range [1, 1e+06]"),
            std::string::npos)
      << message(p);
  p = {};
  p.substeps = 0;
  EXPECT_NE(message(p).find("substeps = 0 is outside the allowed range [1, 100]"),
            std::string::npos);
  p = {};
  p.velocity_limit_m_s = NAN;
  EXPECT_NE(message(p).find("velocity_limit_m_s = nan"), std::string::npos);
  p = {};
  p.acceleration_floor_m_s2 = 50.0;
  p.acceleration_cap_m_s2 = 10.0;
  EXPECT_NE(
      message(p).find("acceleration_cap_m_s2 = 10 must be at least acceleration_floor_m_s2 = 50"),
      std::string::npos)
      << message(p);
  EXPECT_THROW(ConstrainedTrajectoryGenerator(model, p), config::ConfigError);
}

TEST(ConstrainedTrajectoryGenerator, LimitCapsBoundAMoveBelowTheConfiguredLimits) {
  const NominalModel model(plant::default_plant_params());
  ConstrainedTrajectoryGenerator gen(model, {});
  gen.reset(0.01);
  gen.set_limit_caps({0.1, 5.0, 500.0});
  const MotionLimits capped = gen.limits(0.0, 200e5, 1e5);
  EXPECT_EQ(capped.max_velocity_m_s, 0.1);
  EXPECT_EQ(capped.min_velocity_m_s, -0.1);
  EXPECT_EQ(capped.max_acceleration_m_s2, 5.0);
  EXPECT_EQ(capped.min_acceleration_m_s2, -5.0);
  EXPECT_EQ(capped.jerk_m_s3, 500.0);
  double peak_v = 0.0, peak_a = 0.0, peak_j = 0.0;
  int k = 0;
  for (; k < 20000 && std::abs(gen.output().demand.position_m - 0.08) > 1e-6; ++k) {
    const Demand& d = gen.step(0.08, 200e5, 1e5, kTick).demand;
    peak_v = std::max(peak_v, std::abs(d.velocity_m_s));
    peak_a = std::max(peak_a, std::abs(d.acceleration_m_s2));
    peak_j = std::max(peak_j, std::abs(d.jerk_m_s3));
  }
  EXPECT_LT(k, 20000);
  EXPECT_LE(peak_v, 0.1 * (1 + 1e-3));
  EXPECT_GT(peak_v, 0.099);  // the cap is reached, not undershot
  EXPECT_LE(peak_a, 5.0 * (1 + 1e-2));
  EXPECT_LE(peak_j, 500.0 * (1 + 1e-2));  // the filter sees the position held per sub-step
  // 70 mm at 0.1 m/s: at least 0.7 s; uncapped it takes ~0.2 s.
  EXPECT_GT(k * kTick, 0.7);
  // Caps above the configured limits change nothing; 0 restores them.
  gen.set_limit_caps({10.0, 1e4, 1e6});
  EXPECT_EQ(gen.limits(0.0, 200e5, 1e5),
            ConstrainedTrajectoryGenerator(model, {}).limits(0.0, 200e5, 1e5));
  gen.set_limit_caps({});
  EXPECT_EQ(gen.limits(0.0, 200e5, 1e5).max_velocity_m_s, 0.45);
}

TEST(ConstrainedTrajectoryGenerator, StepAllocatesNothing) {
  const NominalModel model(plant::default_plant_params());
  ConstrainedTrajectoryGenerator gen(model, {});
  gen.reset(0.05);
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int k = 0; k < 5000; ++k) {
    if (k == 2500) gen.reset(Demand{0.06, 0.1, 1.0, 0.0});
    sink += gen.step(k < 1000 ? 0.09 : 0.02, 200e5 - k, 1e5, kTick).demand.jerk_m_s3;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::control
