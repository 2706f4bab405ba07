// Classical fixed-step Runge-Kutta 4 for the plant state. RT-safe (fixed-size vectors).
//
// Why RK4 (measured, see tests/plant/reference_solver_test.cpp and isa-bench): the plant's
// stiffest modes are the chamber pressure at a nearly closed pressure drop (laminar orifice
// slope over the dead volume, ~1.2e5 1/s), the relief valve (~1.8e5 1/s at the dead volume)
// and the end-stop contact of the 0.3 kg piston of the compliance scenario (~8e4 rad/s).
// RK4's stability region reaches -2.78 on the real axis and +/-2.83 on the imaginary one,
// so five 20 us steps per 100 us period keep every mode stable with margin, and its fourth
// order keeps position within 1 um and pressures within 0.1 bar of CVODE (rtol 1e-9).
// Heun (RK2) at the same cost per period would need twice the steps for stability on the
// oscillatory piston/fluid mode (its region excludes the imaginary axis); implicit methods
// cost a Jacobian solve per step for accuracy we already have.
#pragma once

#include "isa/plant/plant_model.hpp"

namespace isa::plant {

// Advances x by h with inputs held, then projects onto the state constraints.
inline void rk4_step(const PlantModel& model, StateVector& x, const PlantInputs& u, double h) {
  const StateVector k1 = model.derivatives(x, u);
  const StateVector k2 = model.derivatives(x + 0.5 * h * k1, u);
  const StateVector k3 = model.derivatives(x + 0.5 * h * k2, u);
  const StateVector k4 = model.derivatives(x + h * k3, u);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  model.project(x);
}

}  // namespace isa::plant
