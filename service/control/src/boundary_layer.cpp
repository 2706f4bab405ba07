#include "isa/control/boundary_layer.hpp"

#include <algorithm>
#include <cmath>

namespace isa::control {

double VaryingBoundaryLayer::equilibrium(double k_desired, double lambda, double b) {
  return std::max(b * k_desired / lambda, kMinPhi);
}

double VaryingBoundaryLayer::rate(double phi, double k_desired, double lambda, double b) {
  if (k_desired >= lambda * phi / b) return -lambda * phi + b * k_desired;
  return -lambda * phi / (b * b) + k_desired / b;
}

void VaryingBoundaryLayer::step(double k_desired, double lambda, double b, double dt_s) {
  const double target = equilibrium(k_desired, lambda, b);
  const double decay_rate = phi_ <= target ? lambda : lambda / (b * b);
  phi_ = std::max(target + (phi_ - target) * std::exp(-decay_rate * dt_s), kMinPhi);
}

}  // namespace isa::control
