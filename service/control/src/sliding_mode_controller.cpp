#include "isa/control/sliding_mode_controller.hpp"

#include <algorithm>
#include <cmath>

#include "isa/control/exact_gain_inversion.hpp"

namespace isa::control {
namespace {

const SmcTuning& validated(const SmcTuning& tuning) {
  tuning.validate();
  return tuning;
}

double saturation(double x) {
  return std::clamp(x, -1.0, 1.0);
}

double exact_weight_of(GainInversionKind kind) {
  return kind == GainInversionKind::kExact ? 1.0 : 0.0;
}

}  // namespace

SlidingModeController::SlidingModeController(const NominalModel& model, const SmcTuning& tuning)
    : model_(&model),
      gain_model_(model),
      active_(validated(tuning)),
      target_(tuning),
      exact_weight_(exact_weight_of(tuning.inversion)) {}

void SlidingModeController::set_tuning(const SmcTuning& tuning) {
  target_ = validated(tuning);
}

double SlidingModeController::switching_gain(double equivalent_control, double g_term) const {
  const double b = active_.gain_bound;
  return (b - 1.0) * std::abs(equivalent_control) +
         b * (active_.g_factor * std::abs(g_term) + active_.eta_m_s3);
}

void SlidingModeController::slew_tuning(double dt_s) {
  const double w = 1.0 - std::exp(-dt_s / kTuningSlew_s);
  active_.lambda_rad_s += w * (target_.lambda_rad_s - active_.lambda_rad_s);
  active_.eta_m_s3 += w * (target_.eta_m_s3 - active_.eta_m_s3);
  active_.gain_bound += w * (target_.gain_bound - active_.gain_bound);
  active_.g_factor += w * (target_.g_factor - active_.g_factor);
  const double exact_target = exact_weight_of(target_.inversion);
  exact_weight_ += w * (exact_target - exact_weight_);
  if (std::abs(exact_target - exact_weight_) < kBlendSnap) {
    exact_weight_ = exact_target;
    active_.inversion = target_.inversion;
  }
}

GainInverse SlidingModeController::invert(const GainConditions& conditions, double demanded) const {
  if (exact_weight_ == 0.0)
    return ControlGainModel::invert(gain_model_.linearise(conditions), demanded);
  const GainInverse exact = ExactGainInversion::invert(gain_model_.curve(conditions), demanded,
                                                       gain_model_.min_gradient_1_s3_m());
  if (exact_weight_ == 1.0) return exact;
  // A change of the inversion slewing: blend the spool positions.
  const GainInverse piecewise =
      ControlGainModel::invert(gain_model_.linearise(conditions), demanded);
  return {piecewise.spool_m + exact_weight_ * (exact.spool_m - piecewise.spool_m),
          exact_weight_ >= 0.5 ? exact.region : piecewise.region};
}

void SlidingModeController::reset(const Demand& d) {
  const double g_desired = model_->stiffness_over_mass_1_s2(d.position_m) * d.velocity_m_s;
  const double k_desired = switching_gain(d.jerk_m_s3 + g_desired, g_desired);
  boundary_layer_.reset(k_desired, active_.lambda_rad_s, active_.gain_bound);
  boundary_layer_ready_ = true;
}

SmcOutput SlidingModeController::step(const plant::SensorFrame& frame, const StateEstimate& x,
                                      const Demand& d, double dt_s) {
  if (!boundary_layer_ready_) reset(d);
  slew_tuning(dt_s);
  const double lambda = active_.lambda_rad_s;
  const double b = active_.gain_bound;

  // Sec. 3.2: tracking errors and the surface.
  const double e = d.position_m - x.position_m;
  const double e1 = d.velocity_m_s - x.velocity_m_s;
  const double e2 = d.acceleration_m_s2 - x.acceleration_m_s2;
  const double s = e2 + 2.0 * lambda * e1 + lambda * lambda * e;

  // Equivalent control and switching gain at the estimated state (Sec. 3.2, Eq. 40-41).
  const double g_hat = model_->stiffness_over_mass_1_s2(x.position_m) * x.velocity_m_s;
  const double u_hat = d.jerk_m_s3 + g_hat + 2.0 * lambda * e2 + lambda * lambda * e1;
  const double k_x = switching_gain(u_hat, g_hat);

  // ... and at the desired state, which drives the boundary layer (Sec. 3.3).
  const double g_desired = model_->stiffness_over_mass_1_s2(d.position_m) * d.velocity_m_s;
  const double k_desired = switching_gain(d.jerk_m_s3 + g_desired, g_desired);
  boundary_layer_.step(k_desired, lambda, b, dt_s);
  const double phi = boundary_layer_.phi();
  const double k_bar = std::max(VaryingBoundaryLayer::k_bar(k_x, k_desired, lambda, phi, b), 0.0);

  // Sec. 3.4: demanded b-hat, inverted at the live conditions.
  const double demanded = u_hat + k_bar * saturation(s / phi);
  const GainConditions conditions{x.position_m, frame.chamber_pressure_1_Pa,
                                  frame.chamber_pressure_2_Pa, frame.supply_pressure_Pa,
                                  frame.return_pressure_Pa};
  const GainInverse inverse = invert(conditions, demanded);
  const double range = model_->spool_range_m();

  SmcOutput out;
  out.spool_demand_m = std::clamp(inverse.spool_m, -range, range);
  out.spool_saturated = std::abs(inverse.spool_m) > range;
  out.surface_m_s2 = s;
  out.boundary_layer_m_s2 = phi;
  out.switching_gain_m_s3 = k_bar;
  out.equivalent_control_m_s3 = u_hat;
  out.demanded_gain_m_s3 = demanded;
  out.inversion_region = inverse.region;
  return out;
}

}  // namespace isa::control
