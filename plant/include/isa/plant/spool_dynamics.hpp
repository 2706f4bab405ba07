// Servovalve spool dynamics, Eq. (1) after the transport delay:
//   x_s'' = w^2 (x_sd - x_s) - 2 zeta w x_s',   |x_s'| <= R_lim.
// The spool does not depend on the rest of the plant, so it is integrated on its own,
// exactly: the linear phase by its 2x2 transition matrix (precomputed for the fixed step),
// the rate-limited phase as constant-velocity motion, and the switches between them located
// inside the step. A fixed-step integrator that merely clamps the rate would put an O(h^2)
// error into the spool at every rate-limit event; measured, that error dominated the whole
// plant's error against CVODE. RT-safe.
#pragma once

#include <Eigen/Core>

#include "isa/plant/parameters.hpp"

namespace isa::plant {

class SpoolDynamics {
 public:
  // `step_s` is the step advance() takes; it precomputes the transition matrix for it.
  SpoolDynamics(const ServovalveParams& params, double step_s);

  // Advances spool position and velocity by step_s with the demand held at `demand_m`.
  void advance(double& position_m, double& velocity_m_s, double demand_m) const;

  // Unconstrained spool acceleration, Eq. (1).
  double acceleration(double position_m, double velocity_m_s, double demand_m) const {
    return wn_ * wn_ * (demand_m - position_m) - 2.0 * zeta_ * wn_ * velocity_m_s;
  }

 private:
  // Transition matrix of the linear phase over tau (scaling and squaring of a Taylor series).
  Eigen::Matrix2d transition(double tau) const;
  void linear(double& x, double& v, double u, const Eigen::Matrix2d& phi) const;

  double wn_;
  double zeta_;
  double rate_limit_;
  double step_s_;
  Eigen::Matrix2d phi_step_;
};

}  // namespace isa::plant
