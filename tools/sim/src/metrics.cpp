#include "isa/sim/metrics.hpp"

#include <cmath>
#include <numbers>

namespace isa::sim {

double force_limited_frequency_hz(double max_force_N, double mass_kg, double amplitude_m) {
  return std::sqrt(max_force_N / (mass_kg * amplitude_m)) / (2.0 * std::numbers::pi);
}

}  // namespace isa::sim
