#include "isa/control/linear_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "isa/idl/ranges.hpp"

namespace isa::control {
namespace {

// No-load, frictionless steady velocity through an inlet land (area a_in, into the chamber of
// area area_in) and an outlet land (a_out, from the chamber of area area_out), P_in area_in =
// P_out area_out. See the header for the derivation.
double steady_velocity(double kv, double ps, double pr, double area_in, double area_out,
                       double a_in, double a_out) {
  const double drive = ps * area_in - pr * area_out;
  const double resistance = area_in * area_in * area_in / (a_in * a_in) +
                            area_out * area_out * area_out / (a_out * a_out);
  return kv * std::sqrt(std::max(drive, 0.0) / resistance);
}

// Kv of one direction (header): v(x_b) / x_b (Eq. 39), or the slope of v(opening) across the
// linear region [x_t, x_b] of `inlet`.
double velocity_gain(const NominalModel& model, const plant::SpoolLand& inlet,
                     const plant::SpoolLand& outlet, double area_in, double area_out,
                     bool incremental) {
  const plant::FluidParams& fluid = model.params().fluid;
  const auto velocity = [&](double x) {
    return steady_velocity(model.flow_constant(), fluid.supply_pressure_Pa,
                           fluid.return_pressure_Pa, area_in, area_out, inlet.area_m2(x),
                           outlet.area_m2(x));
  };
  const double x_t = inlet.params().leakage_breakpoint_m;
  const double x_b = inlet.params().dual_gain_breakpoint_m;
  if (!incremental) return velocity(x_b) / x_b;
  return (velocity(x_b) - velocity(x_t)) / (x_b - x_t);
}

void throw_design_error(const std::string& problem) {
  throw config::ConfigError({"linear controller design: " + problem});
}

}  // namespace

void LinearTuning::describe(config::FieldVisitor& v) {
  namespace r = idl::ranges;  // the wire's ranges, shared with the clients
  v.number("damping_ratio", damping_ratio,
           {r::kLinearDampingRatio.min, r::kLinearDampingRatio.max});
  v.number("phase_margin_rad", phase_margin_rad,
           {r::kLinearPhaseMargin_rad.min, r::kLinearPhaseMargin_rad.max});
  v.flag("dual_gain_compensation", dual_gain_compensation);
  v.flag("incremental_velocity_gain", incremental_velocity_gain);
}

void LinearTuning::validate() const {
  config::validate_fields(*this, "linear tuning");
}

double LinearDesign::gain_margin_dB() const {
  return 20.0 * std::log10(gain_margin);
}

LinearDesign design_linear_controller(const NominalModel& model, const LinearTuning& tuning) {
  tuning.validate();
  const double m = model.mass_kg();
  const double a1 = model.piston_area_m2();
  const double a2 = model.annulus_area_m2();
  LinearDesign d;

  // Eq. (38) at mid-stroke: V0i = dead volume + A_i L/2.
  const double g0 = model.stiffness_over_mass_1_s2(0.5 * model.stroke_m());
  const double c = model.params().friction.viscous_N_s_m / m;
  d.natural_frequency_rad_s = std::sqrt(g0);
  d.open_loop_damping = c / (2.0 * d.natural_frequency_rad_s);

  // Eq. (39): Kv from the land model (header).
  const bool incremental = tuning.incremental_velocity_gain;
  d.extension_velocity_gain_1_s =
      velocity_gain(model, model.land_d(), model.land_a(), a1, a2, incremental);
  d.retraction_velocity_gain_1_s =
      velocity_gain(model, model.land_b(), model.land_c(), a2, a1, incremental);
  d.velocity_gain_1_s = 0.5 * (d.extension_velocity_gain_1_s + d.retraction_velocity_gain_1_s);
  const double kv = d.velocity_gain_1_s;
  const double wn = d.natural_frequency_rad_s;
  if (!(kv > 0.0) || !(wn > 0.0) || !std::isfinite(kv * wn)) {
    throw_design_error("velocity gain Kv = " + config::format_number(kv) +
                       " 1/s and natural frequency wn = " + config::format_number(wn) +
                       " rad/s must both be positive and finite (check the nominal lands, "
                       "pressures, mass and bulk modulus)");
  }

  // Acceleration feedback for open-loop damping z'; none if the plant is already as damped.
  d.damping_ratio = std::max(tuning.damping_ratio, d.open_loop_damping);
  d.acceleration_gain_s2 = 2.0 * (d.damping_ratio - d.open_loop_damping) / (kv * wn);

  // Phase condition 2 z' q / (1 - q^2) = tan(90 deg - PM), positive root.
  const double z = d.damping_ratio;
  const double t = std::tan(0.5 * std::numbers::pi - tuning.phase_margin_rad);
  d.crossover_ratio = (std::sqrt(z * z + t * t) - z) / t;
  const double q = d.crossover_ratio;
  d.crossover_rad_s = q * wn;
  d.proportional_gain = q * wn * std::hypot(1.0 - q * q, 2.0 * z * q) / kv;

  // Predicted on the design model.
  d.phase_margin_rad = 0.5 * std::numbers::pi - std::atan2(2.0 * z * q, 1.0 - q * q);
  d.gain_margin = 2.0 * z * wn / (d.proportional_gain * kv);
  return d;
}

double dual_gain_compensation(double q, double breakpoint_m, double gain_ratio) {
  const double magnitude = std::abs(q);
  if (magnitude <= breakpoint_m) return q;
  return std::copysign(breakpoint_m + (magnitude - breakpoint_m) / gain_ratio, q);
}

LinearController::LinearController(const NominalModel& model, const LinearTuning& tuning)
    : model_(&model),
      tuning_(tuning),
      design_(design_linear_controller(model, tuning)),
      kp_(design_.proportional_gain),
      ka_s2_(design_.acceleration_gain_s2) {}

void LinearController::set_tuning(const LinearTuning& tuning) {
  stage_design(tuning, design_linear_controller(*model_, tuning));
}

void LinearController::stage_design(const LinearTuning& tuning,
                                    const LinearDesign& design) noexcept {
  design_ = design;
  tuning_ = tuning;
}

void LinearController::reset() {
  kp_ = design_.proportional_gain;
  ka_s2_ = design_.acceleration_gain_s2;
}

LinearOutput LinearController::step(const plant::SensorFrame& /*frame*/, const StateEstimate& x,
                                    const Demand& demand, double dt_s) {
  if (dt_s > 0.0 && std::isfinite(dt_s)) {
    const double w = 1.0 - std::exp(-dt_s / kTuningSlew_s);
    kp_ += w * (design_.proportional_gain - kp_);
    ka_s2_ += w * (design_.acceleration_gain_s2 - ka_s2_);
  }
  LinearOutput out;
  out.proportional_gain = kp_;
  out.acceleration_gain_s2 = ka_s2_;
  out.proportional_term_m = kp_ * (demand.position_m - x.position_m);
  out.acceleration_term_m = -ka_s2_ * x.acceleration_m_s2;
  out.loop_demand_m = out.proportional_term_m + out.acceleration_term_m;

  // Positive spool opens the extension lands (d, a), negative the retraction lands (b, c):
  // each side is compensated with its supply land's breakpoint and ratio.
  const plant::LandParams& land =
      out.loop_demand_m >= 0.0 ? model_->land_d().params() : model_->land_b().params();
  out.dual_gain_region = std::abs(out.loop_demand_m) > land.dual_gain_breakpoint_m;
  const double spool =
      tuning_.dual_gain_compensation
          ? dual_gain_compensation(out.loop_demand_m, land.dual_gain_breakpoint_m, land.gain_ratio)
          : out.loop_demand_m;
  const double range = model_->spool_range_m();
  out.spool_saturated = std::abs(spool) > range;
  out.spool_demand_m = std::clamp(spool, -range, range);
  if (!std::isfinite(out.spool_demand_m)) out.spool_demand_m = 0.0;
  return out;
}

}  // namespace isa::control
