// Constrained trajectory generator: seeded random rest-to-rest moves timed against an
// independent closed-form optimum with asymmetric limits (itself checked by brute force), over
// symmetric limits and both asymmetric orderings; seeded re-targeted moves within the limits
// and continuous; the Table 6 acceleration limits, the series filter, validation and no
// allocation.
#include "isa/control/trajectory_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

#include "allocation_counter.hpp"
#include "time_optimal_move.hpp"

namespace isa::control {
namespace {

constexpr double kTick = 1e-4;  // 10 kHz
constexpr int kSubsteps = 10;
constexpr double kSubstep = kTick / kSubsteps;
constexpr double kStroke = 0.1;

using testing::brute_force_rest_to_rest_s;
using testing::move_limits;
using testing::MoveLimits;
using testing::time_optimal_rest_to_rest_s;

// The seed of the randomised tests: ISA_TEST_SEED if set (to explore other sets), else fixed.
std::uint64_t test_seed() {
  const char* text = std::getenv("ISA_TEST_SEED");
  return text != nullptr ? std::strtoull(text, nullptr, 10) : 20261218u;
}

TEST(TrajectoryOptimum, ClosedFormReproducesTheReferenceDurations) {
  const MotionLimits paper{0.45, -0.45, 30.0, -30.0, 2000.0};
  EXPECT_NEAR(time_optimal_rest_to_rest_s(0.080, paper), 0.2078, 1e-3);
  EXPECT_NEAR(time_optimal_rest_to_rest_s(0.030, paper), 0.0967, 1e-3);
  EXPECT_NEAR(time_optimal_rest_to_rest_s(0.001, paper), 0.0252, 1e-3);
  EXPECT_DOUBLE_EQ(time_optimal_rest_to_rest_s(-0.030, paper),
                   time_optimal_rest_to_rest_s(0.030, paper));
  // Continuous across every case boundary (a_s reached, a_l reached, v reached), for both
  // directions of an asymmetric set (so for both orderings of the limits).
  const MotionLimits l{0.45, -0.30, 40.0, -15.0, 2000.0};
  for (const double sign : {1.0, -1.0}) {
    const MoveLimits m = move_limits(sign, l);
    const double a_s = std::min(m.accelerating_m_s2, m.decelerating_m_s2);
    const double a_l = std::max(m.accelerating_m_s2, m.decelerating_m_s2);
    const auto no_cruise_m = [&](double w) {  // S(w), written out for this check
      const auto half = [&](double a) {
        return w >= a * a / 2000.0 ? w / a + a / 2000.0 : 2.0 * std::sqrt(w / 2000.0);
      };
      return 0.5 * w * (half(m.accelerating_m_s2) + half(m.decelerating_m_s2));
    };
    for (const double w : {a_s * a_s / 2000.0, a_l * a_l / 2000.0, m.velocity_m_s}) {
      if (w > m.velocity_m_s) continue;
      const double d = sign * no_cruise_m(w);
      EXPECT_NEAR(time_optimal_rest_to_rest_s(d * (1 + 1e-9), l),
                  time_optimal_rest_to_rest_s(d * (1 - 1e-9), l), 1e-9)
          << "boundary at peak velocity " << w << " m/s, distance " << d << " m";
    }
  }
}

TEST(TrajectoryOptimum, ClosedFormMatchesABruteForceOptimum) {
  // The brute force is feasible at every step, so it is never faster than the optimum and at
  // most a couple of its steps slower; the closed form must lie in that window. The cases
  // cover one limit reached, both reached, the cruise, both orderings (a retraction
  // accelerates on the negative limit) and asymmetric velocity limits. Where the two
  // acceleration limits are far apart, the durations with the limits confused (both taken as
  // the accelerating one, or both as the decelerating one) are asserted outside the window,
  // so the check can tell the orderings apart.
  constexpr double kStep = 0.5e-3;
  struct Case {
    MotionLimits limits;
    double distance_m;
    bool discriminating;
  };
  const Case cases[] = {
      {{0.45, -0.45, 40.0, -10.0, 2000.0}, 0.005, true},    // accelerating larger; a2 reached
      {{0.45, -0.45, 40.0, -10.0, 2000.0}, -0.005, true},   // retraction: accelerating smaller
      {{0.45, -0.45, 20.0, -10.0, 2000.0}, 0.008, true},    // both reached
      {{0.20, -0.20, 20.0, -10.0, 2000.0}, 0.010, true},    // both reached, cruise
      {{0.20, -0.10, 20.0, -10.0, 2000.0}, -0.010, false},  // retraction, cruise at 0.1 m/s
  };
  for (const Case& c : cases) {
    const double closed = time_optimal_rest_to_rest_s(c.distance_m, c.limits);
    const double brute = brute_force_rest_to_rest_s(c.distance_m, c.limits, kStep);
    const MoveLimits m = move_limits(c.distance_m, c.limits);
    const auto confused = [&](double a) {
      MotionLimits l = c.limits;
      l.max_acceleration_m_s2 = a;
      l.min_acceleration_m_s2 = -a;
      return time_optimal_rest_to_rest_s(c.distance_m, l);
    };
    const double as_accelerating = confused(m.accelerating_m_s2);
    const double as_decelerating = confused(m.decelerating_m_s2);
    std::printf(
        "%+5.1f mm, limits %+.0f / %+.0f m/s^2, %.2f / %.2f m/s: closed form %.5f s, brute force "
        "%.5f s (limits confused: %.5f, %.5f s)\n",
        c.distance_m * 1e3, c.limits.max_acceleration_m_s2, c.limits.min_acceleration_m_s2,
        c.limits.max_velocity_m_s, c.limits.min_velocity_m_s, closed, brute, as_accelerating,
        as_decelerating);
    EXPECT_LE(closed, brute + 1e-12);
    EXPECT_LE(brute, closed + 2.0 * kStep);
    if (c.discriminating) {
      for (const double wrong : {as_accelerating, as_decelerating}) {
        EXPECT_TRUE(wrong > brute + 1e-12 || wrong < brute - 2.0 * kStep) << wrong;
      }
    }
  }
}

// Largest excess beyond each limit: velocity normalised by its limit, acceleration in m/s^2
// (the chatter along an acceleration limit is U h, independent of the limit), jerk
// normalised.
struct Excess {
  double velocity = 0.0, acceleration_m_s2 = 0.0, jerk = 0.0;
  void add(const Demand& s, const MotionLimits& l) {
    velocity = std::max({velocity, s.velocity_m_s / l.max_velocity_m_s - 1.0,
                         s.velocity_m_s / l.min_velocity_m_s - 1.0});
    acceleration_m_s2 = std::max({acceleration_m_s2, s.acceleration_m_s2 - l.max_acceleration_m_s2,
                                  l.min_acceleration_m_s2 - s.acceleration_m_s2});
    jerk = std::max(jerk, std::abs(s.jerk_m_s3) / l.jerk_m_s3 - 1.0);
  }
  void merge(const Excess& o) {
    velocity = std::max(velocity, o.velocity);
    acceleration_m_s2 = std::max(acceleration_m_s2, o.acceleration_m_s2);
    jerk = std::max(jerk, o.jerk);
  }
};

// Arrived: |x - r| < 1 um and |x'| < 1e-4 m/s.
bool arrived(const Demand& s, double target_m) {
  return std::abs(s.position_m - target_m) < 1e-6 && std::abs(s.velocity_m_s) < 1e-4;
}

// The generator's demand is the triple integral of a jerk within +/-U: over each sub-step the
// change of acceleration, velocity and position is what some |u| <= U gives. Returns the
// largest violation, relative to what +/-U alone could explain.
double discontinuity(const Demand& before, const Demand& after, double big_u, double h) {
  const double a = after.acceleration_m_s2 - before.acceleration_m_s2;
  const double v = after.velocity_m_s - before.velocity_m_s - before.acceleration_m_s2 * h;
  const double p = after.position_m - before.position_m - before.velocity_m_s * h -
                   before.acceleration_m_s2 * h * h / 2.0;
  return std::max({std::abs(a) / (big_u * h), std::abs(v) / (big_u * h * h / 2.0),
                   std::abs(p) / (big_u * h * h * h / 6.0)}) -
         1.0;
}

// A move from rest at `start_m`; the target changes at the given times.
struct Move {
  double start_m;
  std::vector<std::pair<double, double>> targets;  // (from time, target), first from 0
};

struct MoveResult {
  Excess excess;
  double discontinuity = -1.0;
  double arrival_s = -1.0;  // at the last target, for good; < 0: not by the end of the run
};

MoveResult run_move(const Move& move, const MotionLimits& limits, double duration_s,
                    int refinement = ZanasiMorselliGenerator::kDefaultSwitchRefinement) {
  ZanasiMorselliGenerator gen(refinement);
  gen.reset(Demand{move.start_m, 0.0, 0.0, 0.0});
  MoveResult result;
  std::size_t leg = 0;
  const auto substeps = static_cast<long>(std::ceil(duration_s / kSubstep));
  for (long n = 0; n < substeps; ++n) {
    const double t = static_cast<double>(n) * kSubstep;
    while (leg + 1 < move.targets.size() && t >= move.targets[leg + 1].first) ++leg;
    const double target = move.targets[leg].second;
    const Demand before = gen.state();
    const Demand& after = gen.substep(target, limits, kSubstep);
    result.excess.add(after, limits);
    result.discontinuity =
        std::max(result.discontinuity, discontinuity(before, after, limits.jerk_m_s3, kSubstep));
    const bool last_leg = leg + 1 == move.targets.size();
    if (!last_leg || !arrived(after, target)) {
      result.arrival_s = -1.0;
    } else if (result.arrival_s < 0.0) {
      result.arrival_s = t + kSubstep;
    }
  }
  return result;
}

// Fixed limit sets: symmetric (the paper's, v j = a^2; a held at its limit, v j > a^2; a never
// reached, v j < a^2) and asymmetric ones, each giving both orderings (its extensions and
// retractions accelerate on different limits), with asymmetric velocity limits too, down to
// small limits with long plateaus (the caps of a slow move).
const std::vector<MotionLimits>& limit_sets() {
  static const std::vector<MotionLimits> sets = {
      {0.45, -0.45, 30.0, -30.0, 2000.0}, {0.45, -0.45, 20.0, -20.0, 2000.0},
      {0.20, -0.20, 40.0, -40.0, 2000.0}, {0.45, -0.45, 40.0, -20.0, 2000.0},
      {0.45, -0.30, 30.0, -15.0, 2000.0}, {0.45, -0.45, 94.0, -64.5, 2000.0},
      {0.30, -0.45, 15.0, -60.0, 2000.0}, {0.45, -0.45, 10.0, -5.0, 2000.0},
      {0.10, -0.30, 3.0, -8.0, 2000.0},
  };
  return sets;
}

// Which limit is larger in the move's direction.
enum Ordering { kAcceleratingLarger, kAcceleratingSmaller, kSymmetric };
constexpr const char* kOrderingNames[] = {"accelerating limit larger", "accelerating limit smaller",
                                          "symmetric"};
Ordering ordering(double distance_m, const MotionLimits& limits) {
  const MoveLimits m = move_limits(distance_m, limits);
  if (m.accelerating_m_s2 > m.decelerating_m_s2) return kAcceleratingLarger;
  return m.accelerating_m_s2 < m.decelerating_m_s2 ? kAcceleratingSmaller : kSymmetric;
}

// A random rest-to-rest move: distance log-uniform over 0.5-80 mm, either direction, within
// the stroke.
Move random_move(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double distance = 0.0005 * std::pow(160.0, unit(rng)) * (unit(rng) < 0.5 ? -1.0 : 1.0);
  const double start = distance > 0.0 ? unit(rng) * (kStroke - distance)
                                      : -distance + unit(rng) * (kStroke + distance);
  return {start, {{0.0, start + distance}}};
}

struct Timing {
  double worst = 0.0, worst_distance_m = 0.0;
  int moves = 0, late = 0, worst_set = -1;
};

struct RestToRestSummary {
  std::array<Timing, 3> timing;  // by Ordering
  Excess excess;
  int unfinished = 0;
};

// `moves` seeded rest-to-rest moves, each timed against the closed-form optimum: the run lasts
// 1.5 times the optimum plus 50 ms, and the arrival must hold to its end.
RestToRestSummary rest_to_rest_moves(std::uint64_t seed, int moves, int refinement) {
  std::mt19937_64 rng(seed);
  RestToRestSummary sum;
  for (int n = 0; n < moves; ++n) {
    const int set = n % static_cast<int>(limit_sets().size());
    const MotionLimits& limits = limit_sets()[static_cast<std::size_t>(set)];
    const Move move = random_move(rng);
    const double distance = move.targets.front().second - move.start_m;
    const double optimum = time_optimal_rest_to_rest_s(distance, limits);
    const MoveResult r = run_move(move, limits, 1.5 * optimum + 0.05, refinement);
    sum.excess.merge(r.excess);
    Timing& timing = sum.timing[ordering(distance, limits)];
    ++timing.moves;
    if (r.arrival_s < 0.0) {
      ++sum.unfinished;
      continue;
    }
    const double ratio = r.arrival_s / optimum;
    if (ratio > 1.02) ++timing.late;
    if (ratio > timing.worst) {
      timing.worst = ratio;
      timing.worst_distance_m = distance;
      timing.worst_set = set;
    }
  }
  std::printf("seed %llu, switch refinement %d, %d rest-to-rest moves of 0.5-80 mm:\n",
              static_cast<unsigned long long>(seed), refinement, moves);
  for (int o = 0; o < 3; ++o) {
    const Timing& t = sum.timing[static_cast<std::size_t>(o)];
    std::printf(
        "  %-27s %4d moves, worst arrival / optimum %.4f (%+.2f mm, limit set %d), %d over "
        "1.02\n",
        kOrderingNames[o], t.moves, t.worst, t.worst_distance_m * 1e3, t.worst_set, t.late);
  }
  std::printf("  max excess: velocity %.2e (relative), acceleration %.4f m/s^2; unfinished %d\n",
              sum.excess.velocity, sum.excess.acceleration_m_s2, sum.unfinished);
  return sum;
}

TEST(ZanasiMorselliGenerator, BrakingOnTheSmallerLimitArrivesOnTime) {
  // The cases that exposed two misses when the decelerating limit binds, both directions:
  //  - +40 / -20 m/s^2, 5 mm: the switch off the chattering limit was never located; the move
  //    stopped 1.8 um short and arrived 7% late;
  //  - +10 / -5 m/s^2, 30 mm: a 67 ms braking plateau chattering inside its limit (mean U h/2
  //    short of it) drifted off its surface and arrived 3.8% late.
  struct Case {
    MotionLimits limits;
    double distance_m;
  };
  const Case cases[] = {
      {{0.45, -0.45, 40.0, -20.0, 2000.0}, 0.005},  {{0.45, -0.45, 40.0, -20.0, 2000.0}, 0.007},
      {{0.45, -0.45, 20.0, -40.0, 2000.0}, -0.005}, {{0.45, -0.45, 10.0, -5.0, 2000.0}, 0.030},
      {{0.45, -0.45, 5.0, -10.0, 2000.0}, -0.030},
  };
  for (const Case& c : cases) {
    const double optimum = time_optimal_rest_to_rest_s(c.distance_m, c.limits);
    const MoveResult r =
        run_move({0.05, {{0.0, 0.05 + c.distance_m}}}, c.limits, 1.5 * optimum + 0.05);
    std::printf("%+.0f mm, %+.0f / %+.0f m/s^2: arrived %.5f s, optimum %.5f s (x %.4f)\n",
                c.distance_m * 1e3, c.limits.max_acceleration_m_s2, c.limits.min_acceleration_m_s2,
                r.arrival_s, optimum, r.arrival_s / optimum);
    EXPECT_GT(r.arrival_s, 0.0);
    EXPECT_LT(r.arrival_s, 1.02 * optimum) << c.distance_m;
  }
}

TEST(ZanasiMorselliGenerator, RandomRestToRestMovesAreTimeOptimal) {
  const std::uint64_t seed = test_seed();
  const RestToRestSummary sum =
      rest_to_rest_moves(seed, 1400, ZanasiMorselliGenerator::kDefaultSwitchRefinement);
  for (int o = 0; o < 3; ++o) {
    const Timing& t = sum.timing[static_cast<std::size_t>(o)];
    EXPECT_GT(t.moves, 300) << kOrderingNames[o] << ", seed " << seed;
    EXPECT_LT(t.worst, 1.02) << kOrderingNames[o] << ": worst at " << t.worst_distance_m * 1e3
                             << " mm, limit set " << t.worst_set << ", seed " << seed;
  }
  EXPECT_EQ(sum.unfinished, 0) << "seed " << seed;
  // The stated bounds (trajectory_generator.hpp): the velocity limit to 5e-5 relative (9e-6 the
  // most measured over 20 seeds), the fixed acceleration limits exactly (to rounding), the
  // jerk exactly.
  EXPECT_LT(sum.excess.velocity, 5e-5) << "seed " << seed;
  EXPECT_LE(sum.excess.acceleration_m_s2, 1e-9) << "seed " << seed;
  EXPECT_LE(sum.excess.jerk, 1e-12) << "seed " << seed;
}

TEST(ZanasiMorselliGenerator, PlainSubsteppingForComparison) {
  // The law held over whole 10 us sub-steps (zanasi-morselli.md "Discrete time"), same moves:
  // a late switch leaves a corrective tail. Printed for the record; asserted loosely.
  const RestToRestSummary sum = rest_to_rest_moves(test_seed(), 450, 0);
  EXPECT_LT(sum.excess.velocity, 5e-3);
  EXPECT_EQ(sum.unfinished, 0);
}

TEST(ZanasiMorselliGenerator, RandomRetargetedMovesKeepTheLimitsAndStayContinuous) {
  // Each move gets one or two new targets at random times during it, anywhere in the stroke.
  // The limits hold to the stated chatter, the demand stays the triple integral of a jerk
  // within +/-U (position, velocity and acceleration continuous), and the last target is
  // reached and held.
  const std::uint64_t seed = test_seed() + 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Excess worst;
  double worst_discontinuity = -1.0;
  int unfinished = 0;
  const int moves = 500;
  for (int n = 0; n < moves; ++n) {
    const MotionLimits& limits = limit_sets()[static_cast<std::size_t>(n) % limit_sets().size()];
    Move move = random_move(rng);
    double t = 0.0;
    const int retargets = 1 + static_cast<int>(unit(rng) < 0.5);
    for (int k = 0; k < retargets; ++k) {
      const double leg_optimum =
          time_optimal_rest_to_rest_s(move.targets.back().second - move.start_m, limits);
      t += unit(rng) * leg_optimum;
      move.targets.push_back({t, unit(rng) * kStroke});
    }
    // Long enough to brake from anywhere and cross the whole stroke.
    const MoveResult r =
        run_move(move, limits, t + 2.0 * time_optimal_rest_to_rest_s(kStroke, limits) + 0.05);
    worst.merge(r.excess);
    worst_discontinuity = std::max(worst_discontinuity, r.discontinuity);
    if (r.arrival_s < 0.0) ++unfinished;
  }
  std::printf(
      "seed %llu, %d re-targeted moves: max excess velocity %.2e (relative), acceleration %.4f "
      "m/s^2, jerk %.1e; discontinuity %.1e; unfinished %d\n",
      static_cast<unsigned long long>(seed), moves, worst.velocity, worst.acceleration_m_s2,
      worst.jerk, worst_discontinuity, unfinished);
  EXPECT_LT(worst.velocity, 5e-5) << "seed " << seed;
  EXPECT_LE(worst.acceleration_m_s2, 1e-9) << "seed " << seed;
  EXPECT_LE(worst.jerk, 1e-12) << "seed " << seed;
  // 1e-3 of U h^3 / 6 = 3e-13 m is the rounding of a position near 0.1 m (~1e-17 m).
  EXPECT_LT(worst_discontinuity, 1e-3) << "seed " << seed;
  EXPECT_EQ(unfinished, 0) << "seed " << seed;
}

TEST(ZanasiMorselliGenerator, ReferenceMovesFinishNearTheOptimum) {
  const MotionLimits limits{0.45, -0.45, 30.0, -30.0, 2000.0};
  for (double distance : {0.080, 0.030, 0.001}) {
    const double optimum = time_optimal_rest_to_rest_s(distance, limits);
    const MoveResult r = run_move({0.01, {{0.0, 0.01 + distance}}}, limits, optimum + 0.05);
    std::printf("%4.0f mm: arrived %.4f s, optimum %.4f s (%+.2f%%)\n", distance * 1e3, r.arrival_s,
                optimum, 100.0 * (r.arrival_s - optimum) / optimum);
    EXPECT_NEAR(r.arrival_s, optimum, 0.02 * optimum);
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
    for (int i = 0; i < kSubsteps; ++i) excess.add(gen.substep(target, limits, kSubstep), limits);
    if (k == 999) {
      EXPECT_NEAR(gen.state().velocity_m_s, 0.45, 1e-3);
    }
    if (k >= 1000) lowest = std::min(lowest, gen.state().position_m);
    if (gen.state().velocity_m_s < -0.44) reversed = true;
  }
  EXPECT_TRUE(reversed);
  EXPECT_LT(excess.velocity, 5e-3);
  EXPECT_LE(excess.acceleration_m_s2, 1e-9);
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
      excess.velocity, excess.acceleration_m_s2, peak_velocity, filtered_peak_velocity,
      generator_peak_acceleration, filtered_peak_acceleration, overshoot, worst_consistency);
  // The accelerating limit falls with the velocity (2.7 m/s^2 at 0.45 m/s) each sub-step; the
  // generator follows it down within U h per sub-step.
  EXPECT_LT(excess.velocity, 5e-3);
  EXPECT_LT(excess.acceleration_m_s2, 0.05);  // m/s^2 above a live limit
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
