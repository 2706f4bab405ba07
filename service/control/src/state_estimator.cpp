#include "isa/control/state_estimator.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

namespace isa::control {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;

const StateEstimator::Params& validated(const StateEstimator::Params& params) {
  params.validate();
  return params;
}

double checked_positive(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw config::ConfigError({std::string("state estimator: nominal model ") + name + " = " +
                               config::format_number(value) + " must be finite and positive"});
  }
  return value;
}

// Kinematic transition over h for x = [y, v, d] (d acts as an acceleration).
Matrix3 transition(double h) {
  Matrix3 phi;
  phi << 1.0, h, 0.5 * h * h, 0.0, 1.0, h, 0.0, 0.0, 1.0;
  return phi;
}

// Process noise over one period h: white acceleration noise of variance accel_var per period
// (the force channel's sample noise over the nominal mass), entering as a constant
// acceleration over the period; and a random walk of d with density q_d [m^2/s^5].
Matrix3 process_noise(double h, double accel_var, double q_d) {
  const Vector3 g(0.5 * h * h, h, 0.0);
  Matrix3 walk;
  const double h2 = h * h, h3 = h2 * h, h4 = h3 * h, h5 = h4 * h;
  walk << h5 / 20.0, h4 / 8.0, h3 / 6.0, h4 / 8.0, h3 / 3.0, h2 / 2.0, h3 / 6.0, h2 / 2.0, h;
  return accel_var * g * g.transpose() + q_d * walk;
}

// Periodic steady-state Kalman gain for a position measurement every `n` periods of `h`.
// Computed in scaled units (time: the sample period T; length: the measurement std) so the
// covariance entries are of order one rather than spanning 1e-13 .. 1e2.
struct SteadyState {
  StateEstimator::Gains gains;
  double innovation_variance_m2;
  // Std of the position sensitivity to theta when a_m is the force channel's noise alone
  // (piston at rest): the floor below which a sample carries no information on the mass.
  double rest_sensitivity_std_m;
};

SteadyState steady_state_gains(double h, int n, double meas_var, double accel_var, double q_d) {
  const double t_unit = h * n;
  const double hs = h / t_unit;
  // Scaled: accel [L/T^2] -> variance * T^4 / L^2; q_d [L^2/T^5] -> * T^5 / L^2.
  const double accel_var_s = accel_var * std::pow(t_unit, 4) / meas_var;
  const double q_d_s = q_d * std::pow(t_unit, 5) / meas_var;
  const Matrix3 phi = transition(hs);
  const Matrix3 q = process_noise(hs, accel_var_s, q_d_s);
  // Lift N periods of prediction: Phi_T = Phi^N, Q_T = sum Phi^i Q Phi^i'.
  Matrix3 phi_t = Matrix3::Identity();
  Matrix3 q_t = Matrix3::Zero();
  for (int i = 0; i < n; ++i) {
    q_t = phi * q_t * phi.transpose() + q;
    phi_t = phi * phi_t;
  }
  Matrix3 p = Matrix3::Identity() * 1e3;  // a posteriori covariance
  Vector3 k = Vector3::Zero();
  double innovation_var = 1.0;
  bool converged = false;
  for (int iteration = 0; iteration < 200000 && !converged; ++iteration) {
    const Matrix3 prior = phi_t * p * phi_t.transpose() + q_t;
    const double s = prior(0, 0) + 1.0;  // innovation variance (R = 1 in scaled units)
    innovation_var = s;
    const Vector3 k_next = prior.col(0) / s;
    // Joseph form: stays symmetric and positive definite.
    Matrix3 i_kh = Matrix3::Identity();
    i_kh.col(0) -= k_next;
    p = i_kh * prior * i_kh.transpose() + k_next * k_next.transpose();
    p = 0.5 * (p + p.transpose());
    converged = iteration > 10 &&
                (k_next - k).cwiseAbs().maxCoeff() <= 1e-14 * k_next.cwiseAbs().maxCoeff();
    k = k_next;
  }
  if (!converged || !k.allFinite()) {
    throw config::ConfigError({"state estimator: the Riccati iteration did not converge"});
  }
  // The sensitivity filter is the closed-loop filter driven by a_m: its covariance under the
  // force noise alone (a discrete Lyapunov equation, iterated; it converges at the filter's
  // rate, which the Riccati iteration has just shown to be stable).
  const Matrix3 q_a = [&] {
    Matrix3 acc = Matrix3::Zero();
    const Vector3 g(0.5 * hs * hs, hs, 0.0);
    for (int i = 0; i < n; ++i) acc = phi * acc * phi.transpose() + accel_var_s * g * g.transpose();
    return acc;
  }();
  Matrix3 i_kh = Matrix3::Identity();
  i_kh.col(0) -= k;
  Matrix3 sigma = q_a;
  for (int iteration = 0; iteration < 100000; ++iteration) {
    const Matrix3 next = phi_t * i_kh * sigma * i_kh.transpose() * phi_t.transpose() + q_a;
    const bool done = (next - sigma).cwiseAbs().maxCoeff() <= 1e-15 * next.cwiseAbs().maxCoeff();
    sigma = next;
    if (done) break;
  }
  return {{k[0], k[1] / t_unit, k[2] / (t_unit * t_unit)},
          innovation_var * meas_var,
          std::sqrt(sigma(0, 0) * meas_var)};
}

}  // namespace

void StateEstimator::Params::describe(config::FieldVisitor& v) {
  int source = static_cast<int>(force_source);
  v.integer("force_source", source, {0.0, 1.0});
  force_source = static_cast<ForceSource>(source);
  v.number("period_s", period_s, {1e-6, 1e-2});
  v.number("position_sample_period_s", position_sample_period_s, {1e-6, 0.1});
  v.number("position_resolution_m", position_resolution_m, {0.0, 1e-3});
  v.number("position_noise_std_m", position_noise_std_m, {0.0, 1e-3});
  v.number("position_latency_s", position_latency_s, {0.0, 0.1});
  v.number("force_noise_std_N", force_noise_std_N, {0.0, 1e4});
  v.number("pressure_noise_std_Pa", pressure_noise_std_Pa, {0.0, 1e7});
  v.number("disturbance_jerk_density_m_s3_rt_Hz", disturbance_jerk_density_m_s3_rt_Hz, {1e-3, 1e5});
  v.number("max_period_s", max_period_s, {1e-6, 1.0});
  v.flag("mass_adaptation_enabled", mass_adaptation_enabled);
  v.number("mass_ratio_min", mass_ratio_min, {0.01, 1.0});
  v.number("mass_ratio_max", mass_ratio_max, {1.0, 100.0});
  v.number("mass_adaptation_memory_s", mass_adaptation_memory_s, {0.01, 1e4});
  v.number("mass_adaptation_model_error_m", mass_adaptation_model_error_m, {0.0, 1e-2});
  v.number("mass_adaptation_excitation_sigma", mass_adaptation_excitation_sigma, {0.0, 1e3});
  v.number("mass_adaptation_min_sensitivity_stds", mass_adaptation_min_sensitivity_stds,
           {0.0, 1e3});
  v.number("mass_adaptation_innovation_sigma", mass_adaptation_innovation_sigma, {1.0, 1e3});
  v.number("mass_adaptation_hold_s", mass_adaptation_hold_s, {0.0, 10.0});
}

void StateEstimator::Params::validate() const {
  using config::format_number;
  Params copy = *this;
  config::RangeValidator validator("state estimator parameters");
  copy.describe(validator);
  if (position_sample_period_s < period_s) {
    validator.add_problem("position_sample_period_s = " + format_number(position_sample_period_s) +
                          " must be at least period_s = " + format_number(period_s));
  }
  if (position_latency_s > position_sample_period_s) {
    validator.add_problem(
        "position_latency_s = " + format_number(position_latency_s) +
        " must not exceed position_sample_period_s = " + format_number(position_sample_period_s));
  }
  if (max_period_s < period_s) {
    validator.add_problem("max_period_s = " + format_number(max_period_s) +
                          " must be at least period_s = " + format_number(period_s));
  }
  if (!(position_resolution_m > 0.0 || position_noise_std_m > 0.0)) {
    validator.add_problem("position_resolution_m = " + format_number(position_resolution_m) +
                          " and position_noise_std_m = " + format_number(position_noise_std_m) +
                          ": at least one must be positive (the encoder's noise)");
  }
  validator.throw_if_problems();
}

StateEstimator::StateEstimator(const NominalModel& model, const Params& params)
    : params_(validated(params)),
      mass_kg_(checked_positive("mass_kg", model.mass_kg())),
      area_1_m2_(checked_positive("piston_area_m2", model.piston_area_m2())),
      area_2_m2_(checked_positive("annulus_area_m2", model.annulus_area_m2())),
      stroke_m_(checked_positive("stroke_m", model.stroke_m())) {
  const double res = params_.position_resolution_m;
  const double meas_var =
      res * res / 12.0 + params_.position_noise_std_m * params_.position_noise_std_m;
  double force_std_N = params_.force_noise_std_N;
  if (params_.force_source == ForceSource::kChamberPressures) {
    force_std_N = params_.pressure_noise_std_Pa * std::hypot(area_1_m2_, area_2_m2_);
  }
  const double accel_std = force_std_N / mass_kg_;
  const double q_d =
      params_.disturbance_jerk_density_m_s3_rt_Hz * params_.disturbance_jerk_density_m_s3_rt_Hz;
  const int n = static_cast<int>(std::lround(params_.position_sample_period_s / params_.period_s));
  const SteadyState steady =
      steady_state_gains(params_.period_s, n < 1 ? 1 : n, meas_var, accel_std * accel_std, q_d);
  gains_ = steady.gains;
  const double model_error = params_.mass_adaptation_model_error_m;
  innovation_variance_m2_ = steady.innovation_variance_m2 + model_error * model_error;
  forgetting_factor_ =
      std::exp(-params_.position_sample_period_s / params_.mass_adaptation_memory_s);
  // A sample is regressed on only if its sensitivity is well above what the force noise makes
  // at rest, and at least k innovation stds (so it carries real information, not a drift of
  // the encoder's quantisation error, which at low speed is anything but white).
  min_sensitivity_m_ =
      std::max(params_.mass_adaptation_excitation_sigma * steady.rest_sensitivity_std_m,
               params_.mass_adaptation_min_sensitivity_stds * std::sqrt(innovation_variance_m2_));
  theta_min_ = 1.0 / params_.mass_ratio_max - 1.0;
  theta_max_ = 1.0 / params_.mass_ratio_min - 1.0;
}

double StateEstimator::model_acceleration(const plant::SensorFrame& frame) const {
  const double force_N =
      params_.force_source == ForceSource::kLoadCell
          ? frame.force_N
          : frame.chamber_pressure_1_Pa * area_1_m2_ - frame.chamber_pressure_2_Pa * area_2_m2_;
  return force_N / mass_kg_;  // Eq. (7) over the nominal mass
}

void StateEstimator::reset(const plant::SensorFrame& frame) {
  const double a_m = model_acceleration(frame);
  const double finite_a_m = std::isfinite(a_m) ? a_m : 0.0;
  // The load-mass estimate survives a reset (the load has not changed); the rest restarts.
  const double theta = state_.initialised ? state_.inverse_mass_gain : 0.0;
  const double theta_var =
      state_.initialised ? state_.inverse_mass_gain_variance : kInitialInverseMassGainVariance;
  const std::uint64_t rejected = state_.rejected_count;
  state_ = State{};
  state_.position_m = std::isfinite(frame.piston_position_m) ? frame.piston_position_m : 0.0;
  state_.model_acceleration_m_s2 = finite_a_m;
  state_.inverse_mass_gain = theta;
  state_.inverse_mass_gain_variance = theta_var;
  state_.disturbance_acceleration_m_s2 = -(1.0 + theta) * finite_a_m;  // at rest: a = 0
  state_.position_sample_count = frame.position_sample_count;
  state_.initialised = true;
  state_.rejected_count = rejected;
  publish(Status::kInitialised, 0.0);
}

void StateEstimator::reset_mass_estimate() {
  // Keep the acceleration estimate continuous: d takes over what theta explained.
  state_.disturbance_acceleration_m_s2 += state_.inverse_mass_gain * state_.model_acceleration_m_s2;
  state_.inverse_mass_gain = 0.0;
  state_.inverse_mass_gain_variance = kInitialInverseMassGainVariance;
  state_.sensitivity_position_m = 0.0;
  state_.sensitivity_velocity_m_s = 0.0;
  state_.sensitivity_disturbance_m_s2 = 0.0;
  publish(output_.status, output_.innovation_m);
}

StateEstimate StateEstimator::step(const plant::SensorFrame& frame, double dt_s) {
  if (!state_.initialised) {
    reset(frame);
    return output_.estimate;
  }
  if (!(dt_s > 0.0 && dt_s <= params_.max_period_s)) {  // also rejects NaN
    ++state_.rejected_count;
    publish(Status::kInvalidPeriod, 0.0);
    return output_.estimate;
  }
  Status status = Status::kPredicted;
  double a_m = model_acceleration(frame);
  if (!std::isfinite(a_m)) {
    a_m = state_.model_acceleration_m_s2;
    status = Status::kInvalidForce;
  }

  State& s = state_;
  const double h = dt_s;
  s.mass_adaptation_hold_s = std::max(0.0, s.mass_adaptation_hold_s - h);
  const std::uint32_t force_channels =
      params_.force_source == ForceSource::kLoadCell
          ? plant::kSaturatedForce
          : plant::kSaturatedChamberPressure1 | plant::kSaturatedChamberPressure2;
  if ((frame.saturated & force_channels) != 0) {
    hold_mass_adaptation();  // a_m is clipped: not Eq. (7)
  }
  const double gain = 1.0 + s.inverse_mass_gain;
  {
    // Predict over dt: a_m linear between the two frames (trapezoid), theta and d held.
    const double a0 = gain * s.model_acceleration_m_s2 + s.disturbance_acceleration_m_s2;
    const double a1 = gain * a_m + s.disturbance_acceleration_m_s2;
    s.position_m += h * s.velocity_m_s + h * h * (2.0 * a0 + a1) / 6.0;
    s.velocity_m_s += 0.5 * h * (a0 + a1);
    // The same prediction differentiated with respect to theta.
    const double s0 = s.model_acceleration_m_s2 + s.sensitivity_disturbance_m_s2;
    const double s1 = a_m + s.sensitivity_disturbance_m_s2;
    s.sensitivity_position_m += h * s.sensitivity_velocity_m_s + h * h * (2.0 * s0 + s1) / 6.0;
    s.sensitivity_velocity_m_s += 0.5 * h * (s0 + s1);
    s.model_acceleration_m_s2 = a_m;
  }

  // Correct, only when a new encoder sample arrived.
  double innovation = 0.0;
  if (frame.position_sample_count != s.position_sample_count) {
    s.position_sample_count = frame.position_sample_count;
    if (std::isfinite(frame.piston_position_m)) {
      innovation = correct(frame.piston_position_m);
      if (status == Status::kPredicted) status = Status::kCorrected;
    } else {
      status = Status::kInvalidPosition;
    }
  }

  project_onto_stroke();

  if (!std::isfinite(s.position_m) || !std::isfinite(s.velocity_m_s) ||
      !std::isfinite(s.disturbance_acceleration_m_s2) || !std::isfinite(s.inverse_mass_gain) ||
      !std::isfinite(s.sensitivity_position_m) || !std::isfinite(s.sensitivity_velocity_m_s) ||
      !std::isfinite(s.sensitivity_disturbance_m_s2)) {
    state_.initialised = false;  // forget the mass estimate too: it may be what diverged
    reset(frame);
    ++state_.rejected_count;
    publish(Status::kDiverged, 0.0);
    return output_.estimate;
  }
  if (static_cast<int>(status) < 0) ++s.rejected_count;
  publish(status, innovation);
  return output_.estimate;
}

double StateEstimator::correct(double measured_position_m) {
  State& s = state_;
  // The estimate at the sample instant, latency L before now: y - L v + L^2/2 a, exact for a
  // constant acceleration over L (the jerk term is below 1e-6 m for L <= 1 ms).
  const double lat = params_.position_latency_s;
  const double accel =
      (1.0 + s.inverse_mass_gain) * s.model_acceleration_m_s2 + s.disturbance_acceleration_m_s2;
  const double at_sample = s.position_m - lat * s.velocity_m_s + 0.5 * lat * lat * accel;
  const double innovation = measured_position_m - at_sample;
  // ... and its sensitivity to theta.
  const double phi = s.sensitivity_position_m - lat * s.sensitivity_velocity_m_s +
                     0.5 * lat * lat * (s.model_acceleration_m_s2 + s.sensitivity_disturbance_m_s2);

  // Kalman correction K nu at the sample instant, carried to now by Phi(L); the sensitivity
  // follows the same linear map with -phi for nu.
  const auto apply = [&](double nu, double& y, double& v, double& d) {
    const double dy = gains_.position * nu;
    const double dv = gains_.velocity_1_s * nu;
    const double dd = gains_.disturbance_1_s2 * nu;
    y += dy + lat * dv + 0.5 * lat * lat * dd;
    v += dv + lat * dd;
    d += dd;
  };
  apply(innovation, s.position_m, s.velocity_m_s, s.disturbance_acceleration_m_s2);
  apply(-phi, s.sensitivity_position_m, s.sensitivity_velocity_m_s, s.sensitivity_disturbance_m_s2);

  adapt_mass(innovation, phi);
  return innovation;
}

void StateEstimator::adapt_mass(double innovation_m, double phi) {
  State& s = state_;
  if (!params_.mass_adaptation_enabled) return;
  // Could a mass in the allowed range explain this innovation? If not, something else acted
  // (a force step on the load, an impact): pause, and let d absorb it first.
  const double reach =
      std::abs(phi) * std::max(theta_max_ - s.inverse_mass_gain, s.inverse_mass_gain - theta_min_);
  const double noise =
      params_.mass_adaptation_innovation_sigma * std::sqrt(innovation_variance_m2_);
  if (std::abs(innovation_m) > reach + noise) hold_mass_adaptation();
  if (s.mass_adaptation_hold_s > params_.mass_adaptation_hold_s) {
    // First half of the pause: the excitation of this interval is contaminated by the event,
    // so it must not be regressed on later either. Keep the sensitivity at zero (the state is
    // taken as given); in the second half it restarts and its restart transient dies out.
    s.sensitivity_position_m = 0.0;
    s.sensitivity_velocity_m_s = 0.0;
    s.sensitivity_disturbance_m_s2 = 0.0;
    return;
  }
  if (s.mass_adaptation_hold_s > 0.0) return;
  if (std::abs(phi) <= min_sensitivity_m_) return;

  // Recursive least squares on theta with exponential forgetting: nu = phi dtheta + noise.
  const double p = s.inverse_mass_gain_variance;
  const double lambda = forgetting_factor_;
  const double k = p * phi / (lambda * innovation_variance_m2_ + phi * phi * p);
  const double next = std::clamp(s.inverse_mass_gain + k * innovation_m, theta_min_, theta_max_);
  const double dtheta = next - s.inverse_mass_gain;
  s.inverse_mass_gain = next;
  s.inverse_mass_gain_variance =
      std::min((p - k * phi * p) / lambda, kInitialInverseMassGainVariance);
  // The state as it would be with the new theta (first order): x += (dx/dtheta) dtheta.
  s.position_m += s.sensitivity_position_m * dtheta;
  s.velocity_m_s += s.sensitivity_velocity_m_s * dtheta;
  s.disturbance_acceleration_m_s2 += s.sensitivity_disturbance_m_s2 * dtheta;
}

void StateEstimator::hold_mass_adaptation() {
  state_.mass_adaptation_hold_s = 2.0 * params_.mass_adaptation_hold_s;
}

void StateEstimator::project_onto_stroke() {
  // The piston cannot pass its end stops (they are stiff: micrometres at full force). An
  // estimate that runs past one met it: stop it there, as the stop stopped the piston, whose
  // deceleration the load cell may not have seen (an impact saturates it).
  State& s = state_;
  s.at_end_stop = false;
  if (s.position_m > stroke_m_) {
    s.position_m = stroke_m_;
    s.velocity_m_s = std::min(s.velocity_m_s, 0.0);
    s.at_end_stop = true;
  } else if (s.position_m < 0.0) {
    s.position_m = 0.0;
    s.velocity_m_s = std::max(s.velocity_m_s, 0.0);
    s.at_end_stop = true;
  }
  if (s.at_end_stop) hold_mass_adaptation();
}

void StateEstimator::publish(Status status, double innovation_m) {
  output_.estimate.position_m = state_.position_m;
  output_.estimate.velocity_m_s = state_.velocity_m_s;
  output_.estimate.acceleration_m_s2 =
      (1.0 + state_.inverse_mass_gain) * state_.model_acceleration_m_s2 +
      state_.disturbance_acceleration_m_s2;
  output_.mass_ratio = 1.0 / (1.0 + state_.inverse_mass_gain);
  output_.model_acceleration_m_s2 = state_.model_acceleration_m_s2;
  output_.disturbance_acceleration_m_s2 = state_.disturbance_acceleration_m_s2;
  output_.innovation_m = innovation_m;
  output_.status = status;
}

}  // namespace isa::control
