// Exact inversion of the control gain, Eq. (35) (beyond the paper): the monotonicity it
// rests on, round trips b-hat(u) -> u in every land region and at every breakpoint, agreement
// with an independent bisection, and the edges (out of reach, no or reversed pressure drop).
#include "isa/control/exact_gain_inversion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "isa/plant/parameters.hpp"

namespace isa::control {
namespace {

constexpr unsigned kSeed = 20261218;
constexpr double kSupply_Pa = 200e5;
constexpr double kReturn_Pa = 1e5;

struct ExactGainInversionTest : ::testing::Test {
  NominalModel model{plant::default_plant_params()};
  ControlGainModel gain{model};
  double range = model.spool_range_m();

  // Seeded conditions: positions across the stroke, both chamber pressures anywhere in
  // [return, supply] (a few exactly at a rail: one land without a pressure drop).
  std::vector<GainConditions> conditions(int count) const {
    std::mt19937_64 rng(kSeed);
    std::uniform_real_distribution<double> position(0.001, 0.099);
    std::uniform_real_distribution<double> pressure(kReturn_Pa, kSupply_Pa);
    std::vector<GainConditions> out;
    for (int i = 0; i < count; ++i) {
      double p1 = pressure(rng);
      double p2 = pressure(rng);
      if (i % 10 == 1) p1 = kSupply_Pa;
      if (i % 10 == 2) p2 = kReturn_Pa;
      if (i % 10 == 3) p1 = kReturn_Pa;
      if (i % 10 == 4) p2 = kSupply_Pa;
      out.push_back({position(rng), p1, p2, kSupply_Pa, kReturn_Pa});
    }
    return out;
  }

  // Every breakpoint of Eq. (36), the range ends, 0, points just beside each, and a grid.
  std::vector<double> spools() const {
    const auto& d = model.land_d().params();
    const auto& c = model.land_c().params();
    const std::vector<double> marks = {0.0,   d.leakage_breakpoint_m,  d.dual_gain_breakpoint_m,
                                       range, -c.leakage_breakpoint_m, -c.dual_gain_breakpoint_m,
                                       -range};
    std::vector<double> out;
    for (const double m : marks) {
      for (const double beside : {-1e-12, 0.0, 1e-12}) {
        if (std::abs(m + beside) <= range) out.push_back(m + beside);
      }
    }
    for (int i = -300; i <= 300; ++i) out.push_back(range * i / 300.0);
    return out;
  }

  GainInverse exact(const GainConditions& c, double x) const {
    return ExactGainInversion::invert(gain.curve(c), x, gain.min_gradient_1_s3_m());
  }

  // The largest of the four land terms of b-hat (GainCurve) at u.
  double largest_term(const GainConditions& c, double u) const {
    const GainCurve g = gain.curve(c);
    return std::max({std::abs(g.c_d) * model.land_d().area_m2(u),
                     std::abs(g.c_c) * model.land_c().area_m2(-u),
                     std::abs(g.c_a) * model.land_a().area_m2(u),
                     std::abs(g.c_b) * model.land_b().area_m2(-u)});
  }

  // The region of Eq. (36) that holds spool position u.
  int region_of(double u) const {
    const auto& d = model.land_d().params();
    const auto& c = model.land_c().params();
    if (u >= 0.0) return u <= d.leakage_breakpoint_m ? 1 : u <= d.dual_gain_breakpoint_m ? 2 : 3;
    return u >= -c.leakage_breakpoint_m ? 4 : u >= -c.dual_gain_breakpoint_m ? 5 : 6;
  }
};

// Independent of the inversion under test: plain bisection on b_hat over the whole range,
// to an interval of 1e-15 m.
double bisect(const ControlGainModel& gain, const GainConditions& c, double x, double lo,
              double hi) {
  while (hi - lo > 1e-15) {
    const double mid = 0.5 * (lo + hi);
    (gain.b_hat(c, mid) < x ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST_F(ExactGainInversionTest, BHatStrictlyIncreasesInTheSpoolWithPressuresBetweenTheRails) {
  // The assumption the bracketed solve rests on, and the analytic slope Newton uses.
  int checked = 0;
  for (const GainConditions& c : conditions(300)) {
    const GainCurve curve = gain.curve(c);
    double previous = -1e300;
    for (int i = -3000; i <= 3000; ++i) {
      const double u = range * i / 3000.0;
      const double b = curve.value(u);
      ASSERT_GT(b, previous) << "seed " << kSeed << ", u = " << u
                             << ", P1 = " << c.chamber_pressure_1_Pa
                             << ", P2 = " << c.chamber_pressure_2_Pa;
      ASSERT_GT(curve.slope(u), 0.0) << "seed " << kSeed << ", u = " << u;
      previous = b;
      ++checked;
    }
    // The slope against a central difference, away from the kinks at the breakpoints.
    for (const double u : {-0.45e-3, -0.08e-3, -0.01e-3, 0.01e-3, 0.08e-3, 0.45e-3}) {
      const double h = 1e-9;
      const double difference = (curve.value(u + h) - curve.value(u - h)) / (2.0 * h);
      EXPECT_NEAR(curve.slope(u), difference, 1e-6 * std::abs(difference)) << "u = " << u;
    }
  }
  EXPECT_EQ(checked, 300 * 6001);
}

TEST_F(ExactGainInversionTest, RoundTripsInEveryRegionAndAtEveryBreakpoint) {
  std::array<int, 7> visits{};
  double worst_m = 0.0;
  for (const GainConditions& c : conditions(300)) {
    for (const double u : spools()) {
      const double x = gain.b_hat(c, u);
      const GainInverse inverse = exact(c, x);
      ++visits[static_cast<std::size_t>(inverse.region)];
      // The root is exact to rounding: what b-hat's own rounding (a few ulp of its largest
      // term, the terms partly cancel near u = 0) over the slope allows, or 1e-17 m.
      const double rounding_m = 8.0 * 2.2e-16 * largest_term(c, u) / gain.curve(c).slope(u);
      EXPECT_NEAR(inverse.spool_m, u, std::max(1e-17, rounding_m))
          << "seed " << kSeed << ", P1 = " << c.chamber_pressure_1_Pa
          << ", P2 = " << c.chamber_pressure_2_Pa << ", y = " << c.position_m;
      if (std::abs(inverse.spool_m - u) > 1e-16) {
        EXPECT_EQ(inverse.region, region_of(inverse.spool_m)) << "u = " << u;
      }
      worst_m = std::max(worst_m, std::abs(inverse.spool_m - u));
    }
  }
  std::cout << "exact inversion: worst |u - b-hat^-1(b-hat(u))| = " << worst_m << " m\n";
  for (int region = 1; region <= 6; ++region)
    EXPECT_GT(visits[region], 1000) << "region " << region;
}

TEST_F(ExactGainInversionTest, AgreesWithAnIndependentBisection) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  double worst_m = 0.0;
  for (const GainConditions& c : conditions(200)) {
    const double low = gain.b_hat(c, -range);
    const double high = gain.b_hat(c, range);
    for (int i = 0; i < 20; ++i) {
      const double x = low + (high - low) * fraction(rng);
      const double reference = bisect(gain, c, x, -range, range);
      const double u = exact(c, x).spool_m;
      EXPECT_NEAR(u, reference, 1e-15) << "seed " << kSeed + 1 << ", X = " << x;
      worst_m = std::max(worst_m, std::abs(u - reference));
    }
  }
  std::cout << "exact inversion vs bisection to 1e-15 m: worst difference " << worst_m << " m\n";
}

TEST_F(ExactGainInversionTest, SolvesTheMonotoneCurveForRandomConditionsAndDemands) {
  // 200000 seeded cases, chamber pressures also beyond the rails (reversed drops) and demands
  // also out of reach: the result is the root of the monotone curve inside the range, or
  // outside the range on the demand's side.
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> position(0.0, 0.1);
  std::uniform_real_distribution<double> pressure(0.0, 1.1 * kSupply_Pa);
  std::uniform_real_distribution<double> unit(-1.5, 1.5);
  for (int i = 0; i < 200000; ++i) {
    const GainConditions c{position(rng), pressure(rng), pressure(rng), kSupply_Pa, kReturn_Pa};
    const GainCurve monotone = gain.curve(c).monotone();
    const double low = monotone.value(-range);
    const double high = monotone.value(range);
    const double x = unit(rng) * std::max(std::abs(low), std::abs(high));
    const GainInverse inverse = exact(c, x);
    ASSERT_TRUE(std::isfinite(inverse.spool_m)) << "seed " << kSeed + 2 << ", case " << i;
    if (x > high) {
      ASSERT_GT(inverse.spool_m, range) << "seed " << kSeed + 2 << ", case " << i;
    } else if (x < low) {
      ASSERT_LT(inverse.spool_m, -range) << "seed " << kSeed + 2 << ", case " << i;
    } else {
      ASSERT_LE(std::abs(inverse.spool_m), range) << "seed " << kSeed + 2 << ", case " << i;
      ASSERT_NEAR(monotone.value(inverse.spool_m), x, 1e-14 * std::max(std::abs(low), high))
          << "seed " << kSeed + 2 << ", case " << i;
    }
  }
}

TEST_F(ExactGainInversionTest, BeyondTheFullSpoolItExtrapolatesOutsideTheRange) {
  for (const GainConditions& c : conditions(50)) {
    const double high = gain.b_hat(c, range);
    const double low = gain.b_hat(c, -range);
    const GainInverse up = exact(c, high * (1.0 + 1e-9) + 1e-9);
    EXPECT_GT(up.spool_m, range);
    EXPECT_LT(up.spool_m, range * (1.0 + 1e-6));  // continuous at the range end
    EXPECT_EQ(up.region, 3);
    const GainInverse down = exact(c, 2.0 * low);
    EXPECT_LT(down.spool_m, -range);
    EXPECT_EQ(down.region, 6);
  }
}

TEST_F(ExactGainInversionTest, NoOrReversedPressureDropGivesAFiniteSpoolInTheDemandedDirection) {
  // Chamber 1 at supply and chamber 2 at return: nothing meters for u > 0 (lands d and a see
  // no drop), b-hat only rises towards 0 as the leakage of c and b closes: a positive X is out
  // of reach and the spool goes to the end.
  const GainConditions railed{0.05, kSupply_Pa, kReturn_Pa, kSupply_Pa, kReturn_Pa};
  const GainInverse up = exact(railed, 1e3);
  EXPECT_TRUE(std::isfinite(up.spool_m));
  EXPECT_GT(up.spool_m, range);
  // Chamber 1 above supply (external load): land d's drop is reversed and left out; the
  // result is the root of the remaining, increasing, curve.
  const GainConditions reversed{0.05, 215e5, 1e5, kSupply_Pa, kReturn_Pa};
  const GainCurve monotone = gain.curve(reversed).monotone();
  EXPECT_LT(gain.curve(reversed).c_d, 0.0);
  EXPECT_EQ(monotone.c_d, 0.0);
  const double x = monotone.value(-0.3e-3);
  const GainInverse inverse = exact(reversed, x);
  EXPECT_NEAR(inverse.spool_m, -0.3e-3, 1e-15);
  EXPECT_EQ(inverse.region, 6);
  // No supply at all: b-hat is zero everywhere; the floored end slope keeps it finite.
  const GainConditions dead{0.05, kReturn_Pa, kReturn_Pa, kReturn_Pa, kReturn_Pa};
  EXPECT_TRUE(std::isfinite(exact(dead, -10.0).spool_m));
  EXPECT_LT(exact(dead, -10.0).spool_m, -range);
}

}  // namespace
}  // namespace isa::control
