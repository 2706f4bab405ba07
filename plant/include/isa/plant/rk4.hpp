// The plant's fixed-step integrator: classical Runge-Kutta 4 for the hydraulics and
// mechanics, with the spool following its exact solution (SpoolDynamics) at the stage times
// t, t + h/2 and t + h. RT-safe (fixed-size vectors, no allocation).
//
// Why (measured against CVODE, rtol 1e-10, in tests/plant/reference_solver_test.cpp and
// with isa-bench): the stiffest modes (chamber pressure at a nearly closed pressure drop
// over the dead volume, the piston/fluid and end-stop modes of the compliance scenario's
// 0.3 kg piston) sit inside RK4's stability region (-2.78 real, +/-2.83 imaginary) at the
// default step, and fourth order keeps position within 1 um and pressure within 0.1 bar at
// a fraction of an implicit method's cost (no Jacobian, no Newton iteration). What limited
// the accuracy was not the order but the spool's rate-limit switches, hence the exact spool.
// Heun/RK2 would need more steps: its stability region misses the imaginary axis, where the
// lightly damped piston/fluid mode lives.
#pragma once

#include "isa/plant/plant_model.hpp"
#include "isa/plant/spool_dynamics.hpp"

namespace isa::plant {

// Advances x by h (the spool by two half steps of `spool`, which must be built for h/2) with
// the inputs held, then projects onto the state constraints.
inline void rk4_step(const PlantModel& model, const SpoolDynamics& spool, StateVector& x,
                     const PlantInputs& u, double h) {
  double xs_mid = x[kSpoolPosition];
  double vs_mid = x[kSpoolVelocity];
  spool.advance(xs_mid, vs_mid, u.spool_demand_m);
  double xs_end = xs_mid;
  double vs_end = vs_mid;
  spool.advance(xs_end, vs_end, u.spool_demand_m);
  const auto at = [](StateVector stage, double xs, double vs) {
    stage[kSpoolPosition] = xs;
    stage[kSpoolVelocity] = vs;
    return stage;
  };
  const StateVector k1 = model.derivatives(x, u);
  const StateVector k2 = model.derivatives(at(x + 0.5 * h * k1, xs_mid, vs_mid), u);
  const StateVector k3 = model.derivatives(at(x + 0.5 * h * k2, xs_mid, vs_mid), u);
  const StateVector k4 = model.derivatives(at(x + h * k3, xs_end, vs_end), u);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  x[kSpoolPosition] = xs_end;
  x[kSpoolVelocity] = vs_end;
  model.project(x);
}

}  // namespace isa::plant
