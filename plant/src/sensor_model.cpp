#include "isa/plant/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isa::plant {

SensorModel::SensorModel(const SensorParams& params, double stroke_m, double control_period_s)
    : params_(params),
      stroke_m_(stroke_m),
      position_decimation_(params.ideal
                               ? 1
                               : std::max<std::uint64_t>(
                                     1, static_cast<std::uint64_t>(std::lround(
                                            1.0 / (params.position_rate_hz * control_period_s))))),
      rng_(static_cast<std::uint64_t>(params.noise_seed)) {}

double SensorModel::noise(double std_dev) {
  if (!params_.noise_enabled || params_.ideal || std_dev == 0.0) return 0.0;
  // Box-Muller on mt19937_64 (whose sequence the standard fixes), so a seed gives the same
  // noise with every standard library; std::normal_distribution does not promise that.
  constexpr double kScale = 1.0 / 18446744073709551616.0;  // 2^-64
  const double u1 = (static_cast<double>(rng_()) + 0.5) * kScale;
  const double u2 = (static_cast<double>(rng_()) + 0.5) * kScale;
  return std_dev * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

SensorModel::Reading SensorModel::adc(const AnalogChannelParams& c, double value) {
  if (params_.ideal) return {value, false};
  const double noisy = value + noise(c.noise_std);
  const double levels = std::ldexp(1.0, c.bits) - 1.0;
  const double step = (c.max - c.min) / levels;
  const double code = std::clamp(std::round((noisy - c.min) / step), 0.0, levels);
  return {c.min + code * step, code == 0.0 || code == levels};  // the reading sits at an end
}

SensorModel::Reading SensorModel::encoder(double position_m) {
  if (params_.ideal) return {position_m, false};
  const double noisy = position_m + noise(params_.position_noise_std_m);
  const double res = params_.position_resolution_m;
  const double full_scale = std::round(stroke_m_ / res);
  const double counts = std::clamp(std::round(noisy / res), 0.0, full_scale);
  return {counts * res, counts == 0.0 || counts == full_scale};
}

void SensorModel::sample(const SensedQuantities& q, std::uint64_t period, double time_s,
                         SensorFrame& out) {
  std::uint32_t saturated = out.saturated & kSaturatedPosition;  // held with the position
  if (period % position_decimation_ == 0) {
    const Reading position = encoder(q.piston_position_m);
    out.piston_position_m = position.value;
    ++out.position_sample_count;
    saturated = position.saturated ? kSaturatedPosition : 0u;
  }
  const auto take = [&](const AnalogChannelParams& c, double value, double& field,
                        std::uint32_t bit) {
    const Reading r = adc(c, value);
    field = r.value;
    if (r.saturated) saturated |= bit;
  };
  take(params_.spool, q.spool_position_m, out.spool_position_m, kSaturatedSpool);
  take(params_.force, q.rod_force_N, out.force_N, kSaturatedForce);
  take(params_.pressure, q.supply_pressure_Pa, out.supply_pressure_Pa, kSaturatedSupplyPressure);
  take(params_.pressure, q.return_pressure_Pa, out.return_pressure_Pa, kSaturatedReturnPressure);
  take(params_.pressure, q.chamber_pressure_1_Pa, out.chamber_pressure_1_Pa,
       kSaturatedChamberPressure1);
  take(params_.pressure, q.chamber_pressure_2_Pa, out.chamber_pressure_2_Pa,
       kSaturatedChamberPressure2);
  take(params_.motor_current, q.motor_current_A, out.motor_current_A, kSaturatedMotorCurrent);
  out.saturated = saturated;
  out.time_s = time_s;
}

}  // namespace isa::plant
