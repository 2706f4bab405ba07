// One metering land of the ISA spool, Eq. (2), and orifice flow, Eq. (3)-(4). RT-safe.
//
// Raw area of a land as a function of its opening x (spool travel in the direction that opens
// it):
//   leakage  x <= x_t:        A = gamma exp(k x),  gamma = (w1/k) exp(-k x_t)     (Eq. 2a)
//   linear   x_t < x <= x_b:  A = w1 (x - x_ol)      (A_t = -w1 x_ol)            (Eq. 2b)
//   dual gain x > x_b:        A = w1 (x_b - x_ol) + r w1 (x - x_b),  r = 2.5
// with k = 1/(x_t - x_ol), so area and slope are continuous at x_t. The valve body's series
// orifice A_sat saturates the effective area over the whole range (Eq. 2c), keeping it
// continuous:  A_eff = A A_sat / sqrt(A^2 + A_sat^2).
#pragma once

#include <cmath>

#include "isa/plant/parameters.hpp"

namespace isa::plant {

class SpoolLand {
 public:
  explicit SpoolLand(const LandParams& params);

  // Effective area including the series body orifice (Eq. 2a-c) [m^2]. Inline: the plant
  // evaluates four lands per derivative.
  double area_m2(double opening_m) const {
    const double a = edge_area_m2(opening_m);
    return a * params_.saturation_area_m2 / std::sqrt(a * a + saturation_area_sq_m4_);  // Eq. (2c)
  }
  // Area of the metering edge alone, without the series orifice [m^2].
  double edge_area_m2(double x) const {
    const LandParams& p = params_;
    if (x <= p.leakage_breakpoint_m) {
      // Eq. (2a), written as (w1/k) exp(k (x - x_t)). Far closed, the area underflows to zero.
      const double exponent = leakage_exponent_1_m_ * (x - p.leakage_breakpoint_m);
      return exponent < -60.0 ? 0.0 : area_at_leakage_breakpoint_m2_ * std::exp(exponent);
    }
    if (x <= p.dual_gain_breakpoint_m) return p.area_gradient_m2_m * (x - p.overlap_m);  // Eq. (2b)
    return p.area_gradient_m2_m * ((p.dual_gain_breakpoint_m - p.overlap_m) +
                                   p.gain_ratio * (x - p.dual_gain_breakpoint_m));
  }
  struct AreaAndGradient {
    double area_m2;
    double gradient_m2_m;
  };
  // area_m2 and its derivative d(area_m2)/d(opening) [m^2/m] from one evaluation of the edge
  // (the controller's exact gain inversion needs both at every Newton step).
  AreaAndGradient area_and_gradient(double opening_m) const {
    const LandParams& p = params_;
    const double a = edge_area_m2(opening_m);
    double edge_gradient = p.area_gradient_m2_m;
    if (opening_m <= p.leakage_breakpoint_m) {
      edge_gradient = leakage_exponent_1_m_ * a;
    } else if (opening_m > p.dual_gain_breakpoint_m) {
      edge_gradient = p.gain_ratio * p.area_gradient_m2_m;
    }
    // Eq. (2c) and d/da [a s / sqrt(a^2 + s^2)] = s^3 / (a^2 + s^2)^(3/2)
    const double r = a * a + saturation_area_sq_m4_;
    const double s_over_root = p.saturation_area_m2 / std::sqrt(r);
    return {a * s_over_root, edge_gradient * s_over_root * saturation_area_sq_m4_ / r};
  }
  // d(area_m2)/d(opening) [m^2/m].
  double area_gradient_m2_m(double opening_m) const {
    return area_and_gradient(opening_m).gradient_m2_m;
  }

  const LandParams& params() const { return params_; }

 private:
  LandParams params_;
  double leakage_exponent_1_m_;           // k
  double area_at_leakage_breakpoint_m2_;  // w1 / k
  double saturation_area_sq_m4_;
};

// Turbulent orifice flow Q = kv A sign(dP) sqrt(|dP|) (Eq. 3-4). Below the laminar transition
// pressure dP_t the sqrt law's infinite slope is replaced by the odd cubic
// Q = kv A sqrt(dP_t) (5u - u^3)/4, u = dP/dP_t, which matches value and slope at |dP| = dP_t.
class Orifice {
 public:
  Orifice(double flow_constant, double laminar_transition_pressure_Pa);
  // Flow [m^3/s] through `area_m2` for a pressure drop `dp_Pa` (positive: flow forward).
  double flow_m3_s(double area_m2, double dp_Pa) const {
    if (std::abs(dp_Pa) >= transition_Pa_) {
      return kv_ * area_m2 * std::copysign(std::sqrt(std::abs(dp_Pa)), dp_Pa);
    }
    const double u = dp_Pa / transition_Pa_;
    return kv_ * area_m2 * sqrt_transition_ * (5.0 * u - u * u * u) * 0.25;
  }

 private:
  double kv_;
  double transition_Pa_;
  double sqrt_transition_;
};

}  // namespace isa::plant
