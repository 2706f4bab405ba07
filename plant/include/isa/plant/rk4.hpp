// The plant's fixed-step integrator: classical Runge-Kutta 4 for the hydraulics and
// mechanics, with the spool following its exact solution (SpoolDynamics) at the stage times
// t, t + h/2 and t + h. RT-safe (fixed-size vectors, no allocation).
//
// Why, measured against CVODE (BDF, rtol 1e-10) on 0.5 s of aggressive spool motion
// (tests/plant/reference_solver_test.cpp; isa-bench): four sub-steps keep the position within
// 0.19 um and the chamber pressures within 0.045 bar (limits 1 um, 0.1 bar), and every stiff
// mode (chamber pressure at a nearly closed pressure drop over the dead volume, the
// piston/fluid and end-stop modes of the compliance scenario's 0.3 kg piston) sits inside
// RK4's stability region (-2.78 real, +/-2.83 imaginary); no count from 1 to 10 went unstable.
// An implicit method would pay a Jacobian and Newton iterations for accuracy we already have:
// CVODE at matching accuracy is ~20-30x slower. What limited a plain RK4 was not its order but
// the model's switches (spool rate limit, cavitation floor, end-stop contact): hence the
// exact spool, the smooth gas-release model and the ramped contact damping. Heun/RK2 would
// need more steps: its stability region misses the imaginary axis, where the lightly damped
// piston/fluid mode lives.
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
