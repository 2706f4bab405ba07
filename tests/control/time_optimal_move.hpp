// Time-optimal rest-to-rest moves of a triple integrator with asymmetric limits, independent
// of the generator: a closed form, and a brute-force numeric optimum to check it against.
#pragma once

#include "isa/control/trajectory_generator.hpp"

namespace isa::control::testing {

// The limits of one move in its own direction (magnitudes): the velocity limit and the
// acceleration limits that accelerate and decelerate it. The limits are in absolute
// direction, so a retraction (distance < 0) accelerates on the negative limit and brakes on
// the positive one.
struct MoveLimits {
  double velocity_m_s, accelerating_m_s2, decelerating_m_s2, jerk_m_s3;
};
MoveLimits move_limits(double distance_m, const MotionLimits& limits);

// Closed form. The optimal move accelerates to a peak velocity w, may cruise at the velocity
// limit, and decelerates; each half is the fastest change of velocity by w with its own
// acceleration limit a: tau(w, a) = w/a + a/j if w >= a^2/j (a reached), else 2 sqrt(w/j),
// covering w tau/2 (its acceleration pulse is symmetric in time). Without a cruise the
// distance S(w) = w (tau(w, a1) + tau(w, a2))/2 grows with w, and S(w) = d solves in closed
// form in each of its three pieces (see the .cpp).
double time_optimal_rest_to_rest_s(double distance_m, const MotionLimits& limits);

// Brute force, assuming nothing about the profile's shape: dynamic programming over every
// jerk sequence in {-j, 0, +j} held for steps of h_s, on the exact lattice those sequences
// make (acceleration in multiples of j h, velocity in multiples of j h^2 / 2), keeping per
// (acceleration, velocity) the largest displacement in the move's direction, with every
// limit checked. Returns the first multiple of h_s at which the move's distance is reachable
// at rest. Every such sequence is feasible, so the result is an upper bound on the optimum,
// within a few h_s of it.
double brute_force_rest_to_rest_s(double distance_m, const MotionLimits& limits, double h_s);

}  // namespace isa::control::testing
