// Control-gain model and inversion (paper Sec. 3.4).
#include "isa/control/gain_inversion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "isa/plant/parameters.hpp"

namespace isa::control {
namespace {

struct GainInversion : ::testing::Test {
  NominalModel model{plant::default_plant_params()};
  ControlGainModel gain{model};

  // Seeded grid of live conditions: positions across the stroke, land pressure drops 5..195 bar.
  std::vector<GainConditions> conditions(int count) const {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> position(0.002, 0.098);
    std::uniform_real_distribution<double> pressure(6e5, 195e5);
    std::vector<GainConditions> out;
    for (int i = 0; i < count; ++i)
      out.push_back({position(rng), pressure(rng), pressure(rng), 200e5, 1e5});
    return out;
  }
};

TEST_F(GainInversion, PiecewiseModelIsWithinItsStatedBoundOfEquation35) {
  const double range = model.spool_range_m();
  const double x_t = model.land_d().params().leakage_breakpoint_m;
  double worst_relative = 0.0;
  double worst_near_zero = 0.0;
  for (const GainConditions& c : conditions(300)) {
    const PiecewiseGain pw = gain.linearise(c);
    const double near_zero_scale = pw.gradient_1_s3_m[1] * x_t;
    for (double u = -range; u <= range; u += range / 300.0) {
      const double exact = gain.b_hat(c, u);
      const double error = std::abs(pw.evaluate(u) - exact);
      if (std::abs(u) > 2.0 * x_t) {
        EXPECT_LE(error, ControlGainModel::kRelativeErrorBound * std::abs(exact)) << "u = " << u;
        worst_relative = std::max(worst_relative, error / std::abs(exact));
      } else {
        EXPECT_LE(error, 0.5 * near_zero_scale) << "u = " << u;
        worst_near_zero = std::max(worst_near_zero, error / near_zero_scale);
      }
    }
  }
  std::cout << "piecewise b-hat: worst relative error beyond 2 x_t = " << worst_relative
            << ", worst near zero = " << worst_near_zero << " K2 x_t\n";
}

TEST_F(GainInversion, PiecewiseModelEqualsEquation35AtBreakpointsAndAnchors) {
  EXPECT_GT(gain.region_3_anchor_m(), model.land_d().params().dual_gain_breakpoint_m);
  EXPECT_LE(gain.region_3_anchor_m(), model.spool_range_m());
  for (const GainConditions& c : conditions(50)) {
    const PiecewiseGain pw = gain.linearise(c);
    for (const double u :
         {pw.breakpoint_m[0], pw.breakpoint_m[1], pw.breakpoint_m[2], pw.breakpoint_m[3],
          gain.region_3_anchor_m(), gain.region_6_anchor_m()}) {
      EXPECT_NEAR(pw.evaluate(u), gain.b_hat(c, u), 1e-9 * std::abs(gain.b_hat(c, u))) << u;
    }
  }
}

TEST_F(GainInversion, InversionRoundTripsInAllSixRegionsAndAtEveryBreakpoint) {
  std::array<int, 7> visits{};
  for (const GainConditions& c : conditions(200)) {
    const PiecewiseGain pw = gain.linearise(c);
    std::vector<double> spools;
    for (double u = -0.7e-3; u <= 0.7e-3; u += 0.7e-3 / 97.0) spools.push_back(u);
    spools.insert(spools.end(), pw.breakpoint_m.begin(), pw.breakpoint_m.end());
    spools.push_back(0.0);
    for (const double u : spools) {
      const double x = pw.evaluate(u);
      const GainInverse inverse = ControlGainModel::invert(pw, x);
      ++visits[inverse.region];
      const double scale = pw.gradient_1_s3_m[1] * 1e-12;  // absolute slack near X = 0
      EXPECT_NEAR(pw.evaluate(inverse.spool_m), x, 1e-9 * std::abs(x) + scale);
      EXPECT_NEAR(inverse.spool_m, u, 1e-9 * std::abs(u) + 1e-15);
    }
  }
  for (int region = 1; region <= 6; ++region) EXPECT_GT(visits[region], 100) << "region " << region;
}

TEST_F(GainInversion, RegionsFollowThePapersPseudocodeWithItsTypoCorrected) {
  const PiecewiseGain pw = gain.linearise({0.05, 80e5, 110e5, 200e5, 1e5});
  const auto& v = pw.value_1_s3;
  // Between b(u_b1) and b(u_b2): region 2 (the paper's text would test against b(u_b1) twice
  // and never reach region 2).
  EXPECT_EQ(ControlGainModel::invert(pw, 0.5 * (v[0] + v[1])).region, 2);
  EXPECT_EQ(ControlGainModel::invert(pw, 0.5 * v[0]).region, 1);
  EXPECT_EQ(ControlGainModel::invert(pw, 1.5 * v[1]).region, 3);
  EXPECT_EQ(ControlGainModel::invert(pw, 0.5 * v[2]).region, 4);
  EXPECT_EQ(ControlGainModel::invert(pw, 0.5 * (v[2] + v[3])).region, 5);
  EXPECT_EQ(ControlGainModel::invert(pw, 1.5 * v[3]).region, 6);
  // Continuous through X = 0.
  EXPECT_NEAR(ControlGainModel::invert(pw, 1e-9).spool_m,
              ControlGainModel::invert(pw, -1e-9).spool_m, 1e-15);
}

TEST_F(GainInversion, NoPressureDropKeepsTheModelInvertible) {
  // Chamber 1 at supply and chamber 2 at return: nothing flows for u > 0 (lands d and a see
  // no drop). The floored gradients keep the model increasing and the inverse finite.
  const PiecewiseGain pw = gain.linearise({0.05, 200e5, 1e5, 200e5, 1e5});
  for (const double k : pw.gradient_1_s3_m) {
    EXPECT_GE(k, ControlGainModel::kMinGradientFraction * gain.reference_gradient_1_s3_m());
  }
  const GainInverse up = ControlGainModel::invert(pw, 1e3);
  EXPECT_TRUE(std::isfinite(up.spool_m));
  EXPECT_GT(up.spool_m, 0.0);
  // Reversed drop: chamber 1 above supply (external load).
  const PiecewiseGain reversed = gain.linearise({0.05, 215e5, 1e5, 200e5, 1e5});
  EXPECT_GT(reversed.gradient_1_s3_m[2], 0.0);
  EXPECT_GT(ControlGainModel::invert(reversed, 10.0).spool_m, 0.0);
}

}  // namespace
}  // namespace isa::control
