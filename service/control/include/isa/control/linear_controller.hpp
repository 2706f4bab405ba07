// Linear baseline position controller: proportional plus acceleration feedback with dual gain
// compensation (paper Sec. 4, Fig. 5; shared/reference/linear-controller.md).
//
//   q = Kp (y_d - y) - Ka y''                        loop demand [m of spool]
//   u = DGC(q), clamped to the spool range            spool demand
//   DGC(q) = q                                   |q| <= x_b
//          = sgn(q) [x_b + (|q| - x_b) / r]       |q| >  x_b   (r = 2.5, the land gain ratio)
// so the loop sees the gain of the linear land region everywhere.
//
// Design (at construction, from the nominal model; never hard-coded). Linearised plant below
// the dual-gain breakpoint, valve ignored (Eq. 37-39):
//   y/u = b0 / (s (s^2 + c s + g0)) = Kv / (s (s^2/wn^2 + 2 zn s/wn + 1))
//   g0 = beta/m (A1^2/V01 + A2^2/V02)   V0i the chamber volumes at MID-STROKE     (Eq. 38)
//   b0 = Kv g0,  Kv = ydot_ss/u_ss                                               (Eq. 39)
//   c  = sigma/m (viscous friction over mass; y''' = b0 u - g0 y' - c y'' from Eq. 7)
//   wn = sqrt(g0), zn = c/(2 wn).
// Kv: the no-load, frictionless steady piston velocity per metre of spool in the linear land
// region at the nominal supply and return pressures. Extension through lands d (supply -> 1)
// and a (2 -> return), with P1 A1 = P2 A2 and both orifice flows equal to A_i v:
//   v_ext(x) = kv sqrt((Ps A1 - Pr A2) / (A1^3/A_d(x)^2 + A2^3/A_a(x)^2)),
// retraction through lands b (supply -> 2) and c (1 -> return):
//   v_ret(x) = kv sqrt((Ps A2 - Pr A1) / (A2^3/A_b(x)^2 + A1^3/A_c(x)^2)),
// with the lands' effective areas (Eq. 2, series body orifice included; the closed lands'
// leakage neglected). Kv is the mean of the two directions' gains, by default the paper's
// Eq. 39 read literally: steady velocity over steady spool at the dual-gain breakpoint x_b,
//   Kv = v(x_b) / x_b                                  (~487 1/s with the shipped lands)
// the largest spool the linear region allows, so the whole region is covered by one secant
// from the origin. Option `incremental_velocity_gain`: the slope of v across the linear
// region, [v(x_b) - v(x_t)] / (x_b - x_t) (x_t the leakage breakpoint; ~525 1/s): the
// small-signal gain there, which treats the overlap as an offset rather than a gain loss.
// Why the paper's by default: it is the paper's design rule, and it is what reproduces its
// linear baseline. Kv enters Ka and Kp only as 1/Kv, so the smaller Eq. 39 value (490.5 vs
// 525.3 1/s) makes both 7% higher. The design model's margins do not change (Kp Kv and Ka Kv
// are the same), but the plant's small-signal gain is the incremental slope, so the real loop
// has 7% more gain than the design assumed: on the 4 mm step the linear controller overshoots
// ~13% instead of ~10% (the paper: 5%; tools/sim/report/report.md gives both designs).
// Acceleration feedback closes an inner loop: y/u' = Kv / (s (s^2/wn^2 + 2 z' s/wn + 1)),
//   z' = zn + Ka Kv wn / 2   =>   Ka = 2 (z' - zn) / (Kv wn)      (z' = 0.7 by default)
// Proportional gain for phase margin PM: the open loop Kp y/u' has phase
// -90 deg - atan2(2 z' q, 1 - q^2) at q = w/wn, so the crossover ratio q solves
//   2 z' q / (1 - q^2) = tan(90 deg - PM)   =>   q = (sqrt(z'^2 + t^2) - z') / t,  t = tan(90 - PM)
// and Kp puts the crossover there: |Kp y/u'(j q wn)| = 1  =>  Kp = q wn |1 - q^2 + 2j z' q| / Kv.
// The predicted gain margin (phase -180 deg at w = wn) is 2 z' wn / (Kp Kv).
// With the valve (200 Hz, its delay) and the zero-order hold the margins shrink; on the
// linearised model (tests/control/linear_controller_test.cpp): 54 deg / 11.7 dB on the outer
// loop the design shapes, but only ~29 deg / 5.8 dB with the loop broken at the valve command,
// where the acceleration feedback (Ka s^2 through the valve) dominates above wn.
//
// y and y'' come from the StateEstimator (y'' = load-cell force / nominal mass plus the
// estimated disturbance acceleration), like the SMC. RT-safety: step() and reset() are RT-safe
// (no allocation, no exceptions); the constructor, set_tuning() and validate() are not.
// Tuning changes are staged: the active gains slew to the new design with a first-order time
// constant (kTuningSlew_s), so the spool demand does not step.
#pragma once

#include <numbers>

#include "isa/config/field_visitor.hpp"
#include "isa/control/demand.hpp"
#include "isa/control/nominal_model.hpp"
#include "isa/control/state_estimator.hpp"
#include "isa/plant/sensor_frame.hpp"

namespace isa::control {

struct LinearTuning {
  // Open-loop damping ratio z' with acceleration feedback (Sec. 4: 0.7).
  double damping_ratio = 0.7;
  // Phase margin the proportional gain is designed for (Sec. 4: 60 deg).
  double phase_margin_rad = std::numbers::pi / 3.0;
  // Dual gain compensation of the lands' 2.5x area gradient beyond the breakpoint.
  bool dual_gain_compensation = true;
  // Kv (header): false = Eq. 39, v(x_b) / x_b; true = the incremental slope over [x_t, x_b].
  bool incremental_velocity_gain = false;

  // Describes the fields with their ranges (YAML loading and validation share it).
  void describe(config::FieldVisitor& visitor);
  // Throws config::ConfigError naming each bad field, its value and the allowed range.
  void validate() const;
};

// The linearised model and the gains designed on it, with the margins that model predicts.
struct LinearDesign {
  double natural_frequency_rad_s = 0.0;      // wn = sqrt(g0), mid-stroke volumes
  double open_loop_damping = 0.0;            // zn = c / (2 wn), c = sigma / m
  double velocity_gain_1_s = 0.0;            // Kv = ydot_ss / u_ss [(m/s) per m of spool]
  double extension_velocity_gain_1_s = 0.0;  // the two directions' gains Kv averages
  double retraction_velocity_gain_1_s = 0.0;
  double damping_ratio = 0.0;         // z' reached (the target unless zn exceeds it)
  double crossover_ratio = 0.0;       // q = wc / wn
  double crossover_rad_s = 0.0;       // wc
  double proportional_gain = 0.0;     // Kp [m of spool per m of position error]
  double acceleration_gain_s2 = 0.0;  // Ka [m of spool per m/s^2]
  double phase_margin_rad = 0.0;      // predicted on the design model (valve ignored)
  double gain_margin = 0.0;           // predicted, as a ratio
  double gain_margin_dB() const;
};

// Not RT-safe (validates; throws config::ConfigError).
LinearDesign design_linear_controller(const NominalModel& model, const LinearTuning& tuning);

// Dual gain compensation with breakpoint x_b and gradient ratio r (see above). RT-safe.
double dual_gain_compensation(double loop_demand_m, double breakpoint_m, double gain_ratio);

struct LinearOutput {
  double spool_demand_m = 0.0;        // after DGC, clamped to the spool range
  double loop_demand_m = 0.0;         // q = proportional + acceleration terms
  double proportional_term_m = 0.0;   // Kp (y_d - y)
  double acceleration_term_m = 0.0;   // -Ka y''
  double proportional_gain = 0.0;     // active Kp (slewing after a retune)
  double acceleration_gain_s2 = 0.0;  // active Ka
  bool dual_gain_region = false;      // |q| beyond the breakpoint
  bool spool_saturated = false;       // DGC(q) beyond the spool range
};

class LinearController {
 public:
  static constexpr double kTuningSlew_s = 0.01;

  // `model` must outlive the controller. Throws config::ConfigError on a bad tuning.
  LinearController(const NominalModel& model, const LinearTuning& tuning);

  // RT-safe. `frame` is unused (the law needs only the estimate); it keeps the controllers'
  // step() signatures alike.
  LinearOutput step(const plant::SensorFrame& frame, const StateEstimate& estimate,
                    const Demand& demand, double dt_s);
  // Designs for a validated tuning and stages the gains (not RT: may throw). The slew starts
  // at the next step; dual_gain_compensation changes at once.
  void set_tuning(const LinearTuning& tuning);
  // RT-safe: stages a design made (and validated) elsewhere with design_linear_controller,
  // so the RT thread never designs.
  void stage_design(const LinearTuning& tuning, const LinearDesign& design) noexcept;
  // RT-safe. Jumps the active gains to the staged design (e.g. while DISABLED).
  void reset();

  const LinearTuning& tuning() const { return tuning_; }
  // Design of the staged tuning.
  const LinearDesign& design() const { return design_; }

 private:
  const NominalModel* model_;
  LinearTuning tuning_;
  LinearDesign design_;
  double kp_;  // active gains
  double ka_s2_;
};

}  // namespace isa::control
