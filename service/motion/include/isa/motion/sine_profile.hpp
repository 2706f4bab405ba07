// A faded sine and its analytic derivatives: y = c + A e(t) sin(w t), 0 <= t <= length,
// where the envelope e rises from 0 to 1 over [0, fade_in] and falls back over
// [length - fade_out, length] as the quintic smoothstep s(x) = 10x^3 - 15x^4 + 6x^5, whose
// first and second derivatives vanish at both ends. So at t = 0 the demand leaves c at rest
// with zero acceleration and jerk, and at t = length it is back at c at rest: position,
// velocity, acceleration and jerk are continuous at both ends (a fade spanning whole periods
// also keeps the jerk continuous where it meets the full amplitude, since sin(w t) = 0 there).
// Derivatives by the product rule, with S = sin(w t), C = cos(w t):
//   y'   = A (e' S + e w C)
//   y''  = A (e'' S + 2 e' w C - e w^2 S)
//   y''' = A (e''' S + 3 e'' w C - 3 e' w^2 S - e w^3 C)
// RT-safe (pure functions).
#pragma once

#include "isa/control/demand.hpp"

namespace isa::motion {

struct SineSegment {
  double centre_m = 0.0;
  double amplitude_m = 0.0;
  double frequency_Hz = 1.0;
  double fade_in_s = 0.0;   // 0: full amplitude from the start
  double fade_out_s = 0.0;  // 0: full amplitude up to the end
  double length_s = 0.0;    // 0: endless (no fade-out)
};

// The demand at `t_s` after the segment's start (clamped to [0, length]).
control::Demand sine_demand(const SineSegment& segment, double t_s);

// The shortest whole number of periods at `frequency_Hz` lasting at least `min_s` (at least
// one period), as a time.
double whole_periods_s(double frequency_Hz, double min_s);

}  // namespace isa::motion
