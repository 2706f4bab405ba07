// The brake profile: seeded random states brake to rest within the limits without reversing,
// the cruise case against its closed form, and why the trajectory generator is not used.
#include "isa/motion/stopping.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "isa/control/trajectory_generator.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::motion {
namespace {

constexpr double kJerk = 2000.0;

TEST(BrakeProfile, RandomStatesBrakeToRestWithinTheLimitsWithoutReversing) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> velocity(-0.45, 0.45), acceleration(-60, 60),
      deceleration(0.5, 40);
  int too_hard = 0;
  for (int n = 0; n < 2000; ++n) {
    const control::Demand start{0.05, velocity(rng), acceleration(rng), 0.0};
    const double d = deceleration(rng);
    BrakeProfile brake;
    brake.plan(start, d, kJerk);
    // Continuous at the start.
    const control::Demand first = brake.at(0.0);
    ASSERT_EQ(first.position_m, start.position_m);
    ASSERT_EQ(first.velocity_m_s, start.velocity_m_s);
    ASSERT_EQ(first.acceleration_m_s2, start.acceleration_m_s2);
    // Already braking too hard to stop without reversing: it takes the acceleration off, and
    // a second plan brakes the small reverse velocity left.
    const double a_in_motion =
        start.velocity_m_s >= 0 ? start.acceleration_m_s2 : -start.acceleration_m_s2;
    // The jerk limit, raised for an acceleration beyond the deceleration (stopping.hpp).
    const double free = std::max(d, std::sqrt(2 * kJerk * kMaxBrakeSpeedGain_m_s));
    const double jerk = kJerk * std::max(1.0, std::pow(start.acceleration_m_s2 / free, 2));
    const bool reverses =
        a_in_motion < 0 && std::abs(start.velocity_m_s) < a_in_motion * a_in_motion / (2 * jerk);
    too_hard += reverses;
    const double peak_a = std::max(std::abs(start.acceleration_m_s2), d) * (1 + 1e-9);
    for (double t = 0; t <= brake.duration_s() + 1e-3; t += 1e-4) {
      const control::Demand s = brake.at(t);
      ASSERT_LE(std::abs(s.acceleration_m_s2), peak_a);
      ASSERT_LE(std::abs(s.jerk_m_s3), jerk * (1 + 1e-12));
      // Never faster than at the start by more than taking off an acceleration of D adds.
      ASSERT_LE(std::abs(s.velocity_m_s),
                std::abs(start.velocity_m_s) +
                    std::max(d * d / (2 * kJerk), kMaxBrakeSpeedGain_m_s) + 1e-12)
          << n << " t " << t;
      if (!reverses) {
        ASSERT_GE(s.velocity_m_s * start.velocity_m_s, -1e-12) << n << " t " << t;
      }
    }
    if (reverses) {
      EXPECT_NE(brake.end().velocity_m_s, 0.0);
      brake.plan(brake.end(), d, kJerk);
    }
    EXPECT_EQ(brake.end().velocity_m_s, 0.0);
    EXPECT_EQ(brake.end().acceleration_m_s2, 0.0);
    // The planned end is the integrated end (no rounding shortcut beyond 1e-12).
    const control::Demand before_end = brake.at(brake.duration_s() * (1 - 1e-12));
    EXPECT_NEAR(before_end.velocity_m_s, 0.0, 1e-9);
    EXPECT_NEAR(before_end.position_m, brake.end().position_m, 1e-12);
  }
  EXPECT_GT(too_hard, 0);  // the case is exercised
}

// A 40 Hz sine at the velocity cap (A = 1.79 mm: 0.45 m/s, 112 m/s^2) stopped at 45 degrees
// past its centre, still accelerating (79 m/s^2): the brake gains at most
// max(D^2/2J, dv) = 0.225 m/s and stops within 20 mm (at the plain jerk limit it gained
// a^2/2J = 1.6 m/s and travelled 157 mm, into the soft limit).
TEST(BrakeProfile, AFastSinesAccelerationIsTakenOffWithoutGainingSpeed) {
  const double w = 2.0 * std::numbers::pi * 40.0;
  const double amplitude_m = 0.45 / w;
  const double phase = -std::numbers::pi / 4.0;
  const control::Demand start{0.05 + amplitude_m * std::sin(phase),
                              amplitude_m * w * std::cos(phase),
                              -amplitude_m * w * w * std::sin(phase), 0.0};
  ASSERT_GT(start.acceleration_m_s2, 70.0);
  BrakeProfile brake;
  brake.plan(start, 20.0, kJerk);
  double fastest = 0.0;
  for (double t = 0; t <= brake.duration_s(); t += 1e-5)
    fastest = std::max(fastest, brake.at(t).velocity_m_s);
  EXPECT_LE(fastest, start.velocity_m_s + kMaxBrakeSpeedGain_m_s + 1e-9);
  EXPECT_EQ(brake.end().velocity_m_s, 0.0);
  EXPECT_LT(brake.end().position_m - start.position_m, 0.02) << "travel";
}

// A generator taking over from the same state releases the acceleration first: continuous at
// the start, at most 0.225 m/s gained, acceleration 0 at the end; a small acceleration (below
// sqrt(2 J 0.225) = 30 m/s^2) is left to the generator (no release).
TEST(AccelerationRelease, TakesALargeAccelerationOffWithoutGainingMoreThanTheLimit) {
  const control::Demand start{0.05, 0.32, 79.0, 0.0};
  AccelerationRelease release;
  release.plan(start, kJerk);
  ASSERT_GT(release.duration_s(), 0.0);
  EXPECT_EQ(release.at(0.0).position_m, start.position_m);
  EXPECT_EQ(release.at(0.0).velocity_m_s, start.velocity_m_s);
  EXPECT_EQ(release.at(0.0).acceleration_m_s2, start.acceleration_m_s2);
  const control::Demand end = release.at(release.duration_s());
  EXPECT_EQ(end.acceleration_m_s2, 0.0);
  EXPECT_NEAR(end.velocity_m_s, start.velocity_m_s + kMaxBrakeSpeedGain_m_s, 1e-12);
  // Past its end it goes on at that velocity (a period that straddles the end).
  const control::Demand later = release.at(release.duration_s() + 1e-4);
  EXPECT_NEAR(later.position_m, end.position_m + end.velocity_m_s * 1e-4, 1e-15);
  release.plan(control::Demand{0.05, 0.32, 29.0, 0.0}, kJerk);
  EXPECT_EQ(release.duration_s(), 0.0);
}

TEST(BrakeProfile, CruiseBrakeMatchesTheClosedForm) {
  // From 0.4 m/s, a = 0: t = v/D + D/J, distance v t / 2 (trapezoid); below D^2/J the
  // deceleration peaks at sqrt(J v): t = 2 sqrt(v/J), distance v sqrt(v/J).
  BrakeProfile brake;
  brake.plan(control::Demand{0.02, 0.4, 0.0, 0.0}, 5.0, kJerk);
  const double t = 0.4 / 5.0 + 5.0 / kJerk;
  EXPECT_NEAR(brake.duration_s(), t, 1e-12);
  EXPECT_NEAR(brake.end().position_m, 0.02 + 0.4 * t / 2, 1e-12);
  brake.plan(control::Demand{0.02, -0.01, 0.0, 0.0}, 5.0, kJerk);  // 0.01 < 25 / 2000
  EXPECT_NEAR(brake.duration_s(), 2 * std::sqrt(0.01 / kJerk), 1e-12);
  EXPECT_NEAR(brake.end().position_m, 0.02 - 0.01 * std::sqrt(0.01 / kJerk), 1e-12);
}

TEST(BrakeProfile, TheTrajectoryGeneratorSentToTheRestPositionStopsThere) {
  // Sent to the brake's rest position with the brake's limits, the generator used to pass it by
  // 0.25 mm and come back (its braking plateau chattered inside the limit, U h / 2 short of
  // it); with its acceleration limits held exactly (issue 11) it stops there.
  const control::NominalModel model(plant::default_plant_params());
  control::ConstrainedTrajectoryGenerator generator(model, {});
  generator.reset(control::Demand{0.03, 0.45, 0.0, 0.0});
  generator.set_limit_caps({0.0, 2.0, 0.0});
  BrakeProfile brake;
  brake.plan(generator.output().generator, 2.0, kJerk);
  const double rest = brake.end().position_m;
  double furthest = 0.0;
  for (int k = 0; k < 10000; ++k) {
    furthest = std::max(furthest, generator.step(rest, 200e5, 1e5, 1e-4).generator.position_m);
  }
  std::printf("generator overshoot of the rest position: %.4f um\n", (furthest - rest) * 1e6);
  EXPECT_LT(furthest - rest, 1e-7);
  EXPECT_NEAR(generator.output().generator.position_m, rest, 1e-7);
}

}  // namespace
}  // namespace isa::motion
