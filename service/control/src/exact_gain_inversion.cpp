#include "isa/control/exact_gain_inversion.hpp"

#include <algorithm>
#include <array>

namespace isa::control {
namespace {

// The root of the increasing f(u) = b(u) - x in [lo, hi], f(lo) <= 0 <= f(hi).
double solve_in_bracket(const GainCurve& b, double x, double lo, double f_lo, double hi,
                        double f_hi) {
  double u = f_hi > f_lo ? lo - f_lo * (hi - lo) / (f_hi - f_lo) : lo;  // chord point
  for (int i = 0; i < ExactGainInversion::kNewtonSteps; ++i) {
    const GainCurve::ValueAndSlope here = b.value_and_slope(u);
    const double f = here.value_1_s3 - x;
    if (f < 0.0) {
      lo = u;
    } else if (f > 0.0) {
      hi = u;
    } else {
      return u;
    }
    const double newton = u - f / here.slope_1_s3_m;
    u = newton >= lo && newton <= hi ? newton : 0.5 * (lo + hi);  // NaN bisects too
  }
  return u;
}

}  // namespace

GainInverse ExactGainInversion::invert(const GainCurve& curve, double x,
                                       double min_gradient_1_s3_m) {
  const GainCurve b = curve.monotone();
  const NominalModel& m = *b.model;
  const double range = m.spool_range_m();
  const double at_zero = b.value(0.0);
  if (x == at_zero) return {0.0, 1};
  // Outwards from u = 0 on the root's side: the land region ends (Eq. 36's breakpoints, then
  // the range end) and the region numbers.
  const bool positive = x > at_zero;
  const double sign = positive ? 1.0 : -1.0;
  const plant::LandParams& opening = positive ? m.land_d().params() : m.land_c().params();
  const std::array<double, 4> ends = {0.0, sign * opening.leakage_breakpoint_m,
                                      sign * opening.dual_gain_breakpoint_m, sign * range};
  const int first_region = positive ? 1 : 4;
  double previous = at_zero;
  for (int i = 1; i < 4; ++i) {
    const double here = b.value(ends[i]);
    if (sign * (x - here) <= 0.0) {
      const int region = first_region + i - 1;
      const double u = positive
                           ? solve_in_bracket(b, x, ends[i - 1], previous - x, ends[i], here - x)
                           : solve_in_bracket(b, x, ends[i], here - x, ends[i - 1], previous - x);
      return {u, region};
    }
    previous = here;
  }
  // Beyond the full spool: extrapolate from the range end.
  const double end_slope = std::max(b.slope(ends[3]), min_gradient_1_s3_m);
  return {ends[3] + (x - previous) / end_slope, first_region + 2};
}

}  // namespace isa::control
