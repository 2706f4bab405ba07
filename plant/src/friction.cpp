#include "isa/plant/friction.hpp"

#include <algorithm>
#include <cmath>

namespace isa::plant {

Friction::Friction(const FrictionParams& params, double moving_mass_kg)
    : params_(params),
      damping_N_s_m_(2.0 * params.presliding_damping_ratio *
                     std::sqrt(params.presliding_stiffness_N_m * moving_mass_kg)),
      max_deflection_m_(breakaway_force_N() / params.presliding_stiffness_N_m) {}

double Friction::stribeck_bound_N(double speed) const {
  const double ratio = speed / params_.stribeck_velocity_m_s;
  return params_.coulomb_N + (ratio > 60.0 ? 0.0 : params_.static_excess_N * std::exp(-ratio));
}

double Friction::sliding_force_N(double v) const {
  return params_.viscous_N_s_m * v + std::copysign(stribeck_bound_N(std::abs(v)), v);  // Eq. (6)
}

Friction::Result Friction::evaluate(double v, double z) const {
  const bool saturated = std::abs(z) >= max_deflection_m_ && z * v > 0.0;
  const double rate = saturated ? 0.0 : v;
  const double bound = stribeck_bound_N(std::abs(v));
  const double element =
      std::clamp(params_.presliding_stiffness_N_m * z + damping_N_s_m_ * rate, -bound, bound);
  return {element + params_.viscous_N_s_m * v, rate};
}

}  // namespace isa::plant
