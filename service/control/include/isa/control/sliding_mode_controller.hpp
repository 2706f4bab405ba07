// Sliding mode position controller with a varying boundary layer (paper Sec. 3).
//
// With e = y_d - y (Sec. 3.2):
//   s      = e'' + 2 lambda e' + lambda^2 e                          sliding surface
//   u-hat  = y_d''' + g-hat(x) + 2 lambda e'' + lambda^2 e'          equivalent control
//   g-hat  = beta/m (A1^2/V1 + A2^2/V2) x2                           (Sec. 4.1, Eq. 40)
//   K(x)   = (B - 1)|u-hat| + B (G(x) + eta + F),  F = 0 (in eta)    switching gain
//   G(x)   = g_factor beta/m (A1^2/V1 + A2^2/V2) |x2|                (Eq. 41)
//   K-bar  = K(x) - K(x_d) + lambda phi / B, phi by VaryingBoundaryLayer   (Sec. 3.3)
//   X      = u-hat + K-bar sat(s / phi)                              demanded b-hat (Eq. 34)
//   u      = b-hat^-1(x, X)                                          (Sec. 3.4)
// inverted on the paper's six-region model (Eq. 36, gain_inversion.hpp) or, with
// SmcTuning::inversion = kExact, on Eq. (35) itself (exact_gain_inversion.hpp).
// K(x_d) is K at the desired state: u-hat(x_d) = y_d''' + g-hat(x_d), G(x_d) from y_d'.
// K-bar is kept >= 0: a negative switching gain would push away from the surface.
//
// Pure and allocation-free: inputs are the sensor frame (pressures, for b-hat), the state
// estimate, the demand and the period; the output carries the internals telemetry logs.
//
// Tuning changes are bumpless: a new tuning is staged and each parameter moves to it with a
// first-order slew (time constant kTuningSlew_s), so s, K-bar and the spool demand change
// smoothly rather than stepping at the switch. A change of the inversion is slewed the same
// way: the spool demand is the blend (1 - w) u_piecewise + w u_exact, w slewing to 1 (exact)
// or 0 (piecewise); both inverses are computed while w is between. The two differ by the
// piecewise model's error (up to 13% of b-hat beyond 2 x_t): unblended, a switch while moving
// steps the spool by some 20 um in one period (tests/control/
// exact_inversion_closed_loop_test.cpp). Once w is within kBlendSnap of its target it snaps
// there (a residual step below 1e-6 of that difference) and active_tuning().inversion changes.
#pragma once

#include "isa/control/boundary_layer.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/gain_inversion.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/smc_tuning.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

struct SmcOutput {
  double spool_demand_m = 0.0;           // clamped to the spool range
  double surface_m_s2 = 0.0;             // s
  double boundary_layer_m_s2 = 0.0;      // phi
  double switching_gain_m_s3 = 0.0;      // K-bar
  double equivalent_control_m_s3 = 0.0;  // u-hat
  double demanded_gain_m_s3 = 0.0;       // X
  int inversion_region = 0;              // 1..6
  bool spool_saturated = false;          // X beyond what the full spool reaches
};

class SlidingModeController {
 public:
  static constexpr double kTuningSlew_s = 0.01;
  static constexpr double kBlendSnap = 1e-6;

  // `model` must outlive the controller. Throws config::ConfigError on a bad tuning.
  SlidingModeController(const NominalModel& model, const SmcTuning& tuning);

  // RT-safe.
  SmcOutput step(const plant::SensorFrame& frame, const StateEstimate& estimate,
                 const Demand& demand, double dt_s);
  // Stages a validated tuning (validate() first; not RT: may throw). The slew starts at the
  // next step.
  void set_tuning(const SmcTuning& tuning);
  // RT-safe: stages a tuning the caller has already validated (the service validates on its
  // network side and hands the value to the RT thread).
  void stage_validated_tuning(const SmcTuning& tuning) noexcept { target_ = tuning; }
  // Re-initialises the boundary layer for a demand at rest (e.g. on entering HOLD).
  void reset(const Demand& demand);

  const SmcTuning& active_tuning() const { return active_; }
  const SmcTuning& target_tuning() const { return target_; }
  // The weight of the exact inverse in the spool demand: 0 piecewise, 1 exact, between
  // while a change of the inversion slews.
  double exact_inversion_weight() const { return exact_weight_; }

 private:
  double switching_gain(double equivalent_control, double g_term) const;
  void slew_tuning(double dt_s);
  GainInverse invert(const GainConditions& conditions, double demanded) const;

  const NominalModel* model_;
  ControlGainModel gain_model_;
  SmcTuning active_;
  SmcTuning target_;
  double exact_weight_;
  VaryingBoundaryLayer boundary_layer_;
  bool boundary_layer_ready_ = false;
};

}  // namespace isa::control
