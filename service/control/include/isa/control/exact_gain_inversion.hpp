// Exact inversion of the control gain (beyond the paper): the spool position u with
//   b-hat(x, u) = X                                                      (Eq. 35)
// itself, rather than on the six-region model of Eq. (36) (gain_inversion.hpp).
//
// With both chamber pressures between return and supply, b-hat strictly increases in u
// (GainCurve), so one root exists and a bracketed solve finds it. The bracket is the land
// region (Eq. 2) that holds the root: the side of u = 0 from the sign of X - b-hat(0), then
// the breakpoints u_b1, u_b2 (or u_b3, u_b4) and the spool range end, at most four
// evaluations. Inside one region b-hat is smooth (when all lands share their breakpoints, as
// in the parameter file), so Newton's method from the chord point converges fast; each step
// that would leave the bracket is replaced by bisection (which also copes with a kink of a
// land with other breakpoints), and the bracket shrinks with every evaluation. A fixed
// number of steps (kNewtonSteps) reaches the root to rounding over the whole operating range
// (tests/control/exact_gain_inversion_test.cpp), so the cost is bounded: RT-safe and
// allocation-free.
//
// A reversed pressure drop (a chamber above supply, or below return, under an external load)
// makes its land's coefficient negative, and b-hat may then stop increasing. The inversion
// leaves such a land out (GainCurve::monotone()): it is a flow the valve does not meter in the
// modelled direction, and the law's robust term covers the model error, as it does for the
// piecewise model's floored gradients. A demand beyond what the full spool reaches is
// extrapolated from the range end with the end slope (at least `min_gradient`), so the result
// lies outside the range and the controller flags the saturation, as with the piecewise model.
#pragma once

#include "isa/control/gain_inversion.hpp"

namespace isa::control {

struct ExactGainInversion {
  // Newton steps after the bracket. On the test's grid (tests/control/
  // exact_gain_inversion_test.cpp) 4 steps leave up to 5e-15 m (in the leakage regions, where
  // b-hat is exponential), 5 reach rounding (5e-19 m); the sixth is margin.
  static constexpr int kNewtonSteps = 6;

  // RT-safe. `curve`: Eq. (35) at the live conditions; region 1..6 as in Eq. (36), from the
  // root's position against the breakpoints.
  static GainInverse invert(const GainCurve& curve, double x, double min_gradient_1_s3_m);
};

}  // namespace isa::control
