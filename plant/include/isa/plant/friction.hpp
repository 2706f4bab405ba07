// Piston friction, Eq. (6): in steady sliding F = sigma v + sign(v) (Fc + Fs exp(-|v|/cs)).
// RT-safe.
//
// A pure function of velocity cannot hold a stationary piston: sign(v) either chatters or,
// smoothed, creeps. Here the Stribeck bound g(v) = Fc + Fs exp(-|v|/cs) limits a stiff,
// damped presliding element z (an elasto-plastic "bristle"):
//   dz/dt = 0 if |z| >= z_b and z v > 0 (fully deflected, sliding), else v;   z_b = g(0)/k0
//   F     = clamp(k0 z + c0 dz/dt, -g(v), g(v)) + sigma v
// At rest under a force below breakaway Fc + Fs the element deflects (0.6 um at breakaway with
// the default k0) and holds with no drift; above it the element saturates and the force is
// exactly Eq. (6). The right-hand side stays continuous (the clamp), so a fixed-step
// integrator and CVODE see the same smooth problem; no event handling, no chatter.
#pragma once

#include "isa/plant/parameters.hpp"

namespace isa::plant {

class Friction {
 public:
  // `moving_mass_kg` is the mass the friction acts on; it sets the bristle damping c0.
  Friction(const FrictionParams& params, double moving_mass_kg);

  struct Result {
    double force_N;              // opposes positive velocity
    double deflection_rate_m_s;  // dz/dt
  };
  Result evaluate(double velocity_m_s, double deflection_m) const;

  // Eq. (6) steady sliding friction, the bound the bristle model reaches.
  double sliding_force_N(double velocity_m_s) const;
  double breakaway_force_N() const { return params_.coulomb_N + params_.static_excess_N; }
  double max_deflection_m() const { return max_deflection_m_; }

 private:
  double stribeck_bound_N(double speed_m_s) const;
  FrictionParams params_;
  double damping_N_s_m_;
  double max_deflection_m_;
};

}  // namespace isa::plant
