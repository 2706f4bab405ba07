// Fourth-order linear demand filter (paper Sec. 7, Fig. 24): four equal real poles at
// w = 2 pi f (default 10 Hz), y_d / r = w^4 / (s + w)^4, producing the position demand and
// its first three derivatives from one raw demand r.
//
// State: the outputs of a chain of four first-order lags, x1' = w (r - x1), x_i' =
// w (x_{i-1} - x_i), y_d = x4. The derivatives of the output are functions of the state alone:
//   y_d' = w (x3 - x4),  y_d'' = w^2 (x2 - 2 x3 + x4),  y_d''' = w^3 (x1 - 3 x2 + 3 x3 - x4),
// so they are exactly the derivatives of the continuous response and mutually consistent.
// Discretisation: exact for r held over the step. In error coordinates e = x - r (r held),
// e' = w (-I + N) e with N the sub-diagonal shift (nilpotent), so
//   e(t + h) = exp(-p) sum_k (p N)^k / k! e(t),  p = w h   (lower-triangular Toeplitz)
// which also keeps the DC gain exactly one. The map between the chain and (y, y', y'', y''')
// is triangular and invertible, so reset() can start the filter at any demand state (e.g. the
// state another shaper was producing): switching to the filter is bumpless in all four.
// step() and reset() are RT-safe; the constructor and validate() are not.
#pragma once

#include <array>

#include "isa/config/field_visitor.hpp"
#include "isa/control/demand.hpp"

namespace isa::control {

class LinearDemandFilter {
 public:
  struct Params {
    double pole_frequency_hz = 10.0;  // the four equal poles (Sec. 7)

    void describe(config::FieldVisitor& visitor);
    // Throws config::ConfigError naming the field, its value and the allowed range.
    void validate() const;
  };

  // Throws config::ConfigError on bad params. Starts at rest at 0.
  explicit LinearDemandFilter(const Params& params);

  // RT-safe. One period with the raw demand held over it; a non-finite demand holds the last
  // finite one, a period outside (0, inf) holds the output.
  const Demand& step(double raw_demand_m, double dt_s);
  // RT-safe. Starts at the given demand state (position and derivatives up to jerk); the raw
  // demand is taken to be `state.position_m` until the next step.
  void reset(const Demand& state);
  // RT-safe. At rest at `position_m`.
  void reset(double position_m) { reset(Demand{position_m, 0.0, 0.0, 0.0}); }

  const Demand& output() const { return output_; }
  const Params& params() const { return params_; }
  double pole_rad_s() const { return w_; }

 private:
  void update_output();
  void update_transition(double dt_s);

  Params params_;
  double w_;
  std::array<double, 4> chain_{};   // x1..x4
  std::array<double, 4> taylor_{};  // exp(-p) p^k / k!, k = 0..3, for the cached period
  double cached_dt_s_ = -1.0;
  double raw_m_ = 0.0;
  Demand output_;
};

// The four-pole filter's exact response to a step of `amplitude_m` from `start_m` at t = 0
// (position through jerk): y = A (1 - e^{-x} (1 + x + x^2/2 + x^3/6)), x = w t. A demand with
// analytic derivatives, for tests, benchmarks and offline studies. Not the RT filter.
Demand four_pole_step_response(double t_s, double start_m, double amplitude_m, double pole_hz);

}  // namespace isa::control
