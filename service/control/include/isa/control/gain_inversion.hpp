// The control gain of the sliding mode law and its inversion (paper Sec. 3.4).
//
// The law needs the spool position u that makes the modelled jerk input equal a demanded X:
//   b-hat(x, u) = beta/m [A1/V1 Q1(u, P1) + A2/V2 Q2(u, P2)]              (Eq. 35)
// with Q1 the net valve flow into chamber 1 and Q2 the net flow out of chamber 2 (Eq. 3),
// from the live position (volumes) and the live pressure drop across each land. b-hat is
// nonlinear in u (land areas, Eq. 2), so it is approximated by six linear regions with
// breakpoints 0, u_b1..u_b4 (Eq. 36): per spool direction the leakage/overlap region up to
// the lands' leakage breakpoint x_t (u_b1 = x_t, u_b3 = -x_t), the linear region up to the
// dual-gain breakpoint x_b (u_b2 = x_b, u_b4 = -x_b), and the dual-gain region to the end of
// the spool range. Each gradient K1..K6 is a secant of the nonlinear b-hat, so the model is
// continuous and equals Eq. (35) at every breakpoint; regions 1 and 4 pass through the origin
// (the overlap and leakage are averaged over the first 20 um, not inverted: no dead-band jump
// at X = 0). In the dual-gain regions the body's series orifice bends b-hat down; a secant to
// the range end would under-estimate it by up to 20% mid-region, so those secants end at an
// anchor spool position chosen at construction (from the land-area shape, which b-hat follows
// there whatever the pressures) to minimise the worst relative error.
//
// Error bound (tests/control/gain_inversion_test.cpp, seeded grid over positions and land
// pressure drops of 5..195 bar): |b_pw - b-hat| <= kRelativeErrorBound |b-hat| beyond 2 x_t,
// and <= 0.5 K2 x_t below it (the leakage imbalance near u = 0, where b-hat(x, 0) != 0).
//
// No pressure drop across a land (a chamber at supply or return pressure) makes a region's
// secant zero, and a reversed drop (a chamber above supply under an external load) makes it
// negative; either would make the model non-invertible. Each gradient is therefore floored
// at kMinGradientFraction of the gain at a reference condition (mid-stroke, Ps/2 in both
// chambers); the breakpoint values are then accumulated from the floored gradients, so the
// model stays continuous and strictly increasing and the inversion is exact on it. A floored
// region commands spool travel in the demanded direction at a bounded rate; the robust term
// of the law covers the model error there.
//
// The inversion follows the paper's pseudocode, with its typo corrected: in the X >= 0 branch
// the second test compares with b-hat(x, u_b2), not u_b1.
//
// Beyond the paper, exact_gain_inversion.hpp inverts Eq. (35) itself (GainCurve below);
// SmcTuning::inversion selects which one the controller uses. RT-safe.
#pragma once

#include <array>

#include "isa/control/nominal_model.hpp"
#include "isa/plant/spool_land.hpp"

namespace isa::control {

// The live measurements b-hat depends on.
struct GainConditions {
  double position_m;
  double chamber_pressure_1_Pa;
  double chamber_pressure_2_Pa;
  double supply_pressure_Pa;
  double return_pressure_Pa;
};

// Eq. (35) at fixed live conditions. Each orifice flow is its land's area times a factor of
// the land's pressure drop (Eq. 3), so b-hat is linear in the four areas:
//   b-hat(u) = c_d A_d(u) - c_c A_c(-u) + c_a A_a(u) - c_b A_b(-u)
//   c_d = beta/m A1/V1 q(Ps - P1),  c_c = beta/m A1/V1 q(P1 - Pr),
//   c_a = beta/m A2/V2 q(P2 - Pr),  c_b = beta/m A2/V2 q(Ps - P2),
// q(dP) the flow per unit area. Every area grows strictly with its opening (Eq. 2), so b-hat
// strictly increases in u whenever no coefficient is negative and one is positive, i.e.
// whenever both chamber pressures lie within [Pr, Ps] and Ps > Pr.
struct GainCurve {
  const NominalModel* model;
  double c_d, c_c, c_a, c_b;  // [m/s^3 per m^2 of land area]

  struct ValueAndSlope {
    double value_1_s3;    // b-hat [m/s^3]
    double slope_1_s3_m;  // d b-hat / du [m/s^3 per m]
  };
  double value(double u) const;  // b-hat [m/s^3], Eq. (35)
  ValueAndSlope value_and_slope(double u) const;
  double slope(double u) const { return value_and_slope(u).slope_1_s3_m; }
  // The same with the negative coefficients (reversed pressure drops) set to zero: strictly
  // increasing unless every coefficient is zero.
  GainCurve monotone() const;
};

// Six-region piecewise linear b-hat (Eq. 36). Region numbers follow the paper: 1..3 for
// u >= 0 outwards, 4..6 for u < 0 outwards.
struct PiecewiseGain {
  std::array<double, 4> breakpoint_m;     // u_b1, u_b2 (> 0), u_b3, u_b4 (< 0)
  std::array<double, 4> value_1_s3;       // b_pw at the breakpoints [m/s^3]
  std::array<double, 6> gradient_1_s3_m;  // K1..K6 [m/s^3 per m of spool]
  double evaluate(double u) const;
};

struct GainInverse {
  double spool_m;  // unclamped: may exceed the spool range when X is out of reach
  int region;      // 1..6
};

class ControlGainModel {
 public:
  static constexpr double kMinGradientFraction = 1e-3;
  static constexpr double kRelativeErrorBound = 0.13;

  explicit ControlGainModel(const NominalModel& model);

  // Eq. (35), nonlinear in u.
  double b_hat(const GainConditions& c, double u) const { return curve(c).value(u); }
  // Eq. (35) at the given conditions, to evaluate at many u.
  GainCurve curve(const GainConditions& c) const;
  // Eq. (36) for the given conditions.
  PiecewiseGain linearise(const GainConditions& c) const;
  // The paper's pseudocode on the piecewise model.
  static GainInverse invert(const PiecewiseGain& pw, double x);

  double reference_gradient_1_s3_m() const { return reference_gradient_; }
  // The least gradient either inversion assumes: kMinGradientFraction of the reference.
  double min_gradient_1_s3_m() const { return kMinGradientFraction * reference_gradient_; }
  // Where the dual-gain secants end (region 3 > 0, region 6 < 0).
  double region_3_anchor_m() const { return anchor_3_; }
  double region_6_anchor_m() const { return anchor_6_; }

 private:
  const NominalModel* model_;
  plant::Orifice orifice_;
  double reference_gradient_;
  double anchor_3_;
  double anchor_6_;
};

}  // namespace isa::control
