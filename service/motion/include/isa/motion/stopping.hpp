// Braking to rest (the stroke range demands are kept in: soft_limits.hpp).
//
// BrakeProfile: the shortest jerk-limited brake from a demand (x0, v0, a0): the jerk at +/-J
// takes the acceleration to the peak deceleration -sgn(v0) A_p (A_p <= D), holds it, and
// takes it back to 0 exactly as the velocity reaches 0. With v >= 0 (the mirror otherwise):
//   a0 >= -D: t2 = (v0 + a0^2/(2J) - D^2/J) / D at A_p = D; if that is negative the
//             deceleration peaks below D: t2 = 0, A_p = sqrt(J v0 + a0^2/2);
//   a0 < -D:  (braking harder than D already) t2 = (v0 - a0^2/(2J)) / D at A_p = D;
//   phase 1 lasts |a0 + A_p| / J, phase 3 A_p / J.
// When the brake is already too hard to stop without reversing (a0 < 0 and v0 < a0^2/(2J)),
// the profile only takes the acceleration off; what is left is planned again from there.
// Taking off an acceleration a0 at the jerk limit first gains a0^2/(2J) of speed: 3.1 m/s
// from a 40 Hz sine at the velocity cap (A w^2 = 112 m/s^2), which then ran into the soft
// limit. So J is raised to J (a0/A_f)^2 when |a0| > A_f = max(D, sqrt(2 J dv)), dv =
// kMaxBrakeSpeedGain_m_s: the gain (and a reversal) stays within max(D^2/(2J), dv); below
// A_f J is kept (every stop from a generator-driven motion: see the constant).
// Position, velocity and acceleration are continuous (from the demand it starts at), the jerk
// is bang-bang as the trajectory generator's. The trajectory generator sent to the rest
// position at these limits used to overshoot it and come back (0.25 mm at 2 m/s^2 from
// 0.45 m/s) until its acceleration limits were held exactly (issue 11); it now stops there
// (tests/motion), but a stop keeps this closed form, whose end is known when it starts.
// RT-safe (closed form, no allocation).
#pragma once

#include <algorithm>
#include <array>

#include "isa/control/demand.hpp"
#include "isa/motion/soft_limits.hpp"

namespace isa::motion {

// The speed a brake may gain while it takes off an acceleration at the plain jerk limit: half
// the generator's default velocity cap (0.45 m/s). At J = 2000 m/s^3 that keeps J up to
// A_f = 30 m/s^2, above the generator's own peak acceleration at 200 bar (27.6 m/s^2,
// measured on the default plant, 10 <-> 90 mm moves), so only faster demands (a sine, a raw
// stream) are braked with a raised jerk.
inline constexpr double kMaxBrakeSpeedGain_m_s = 0.225;

// The jerk that takes `acceleration_m_s2` off without gaining more speed than an acceleration
// of max(`deceleration_m_s2`, sqrt(2 J kMaxBrakeSpeedGain_m_s)) would at `jerk_m_s3` (J):
// J itself below that, J (a / that)^2 above.
double release_jerk_m_s3(double acceleration_m_s2, double deceleration_m_s2, double jerk_m_s3);

// AccelerationRelease: the acceleration taken to zero at release_jerk_m_s3(a0, 0, J), position
// and velocity continuous, before a drive that starts from rest acceleration takes over (the
// trajectory generator at its jerk limit from a fast sine's 112 m/s^2 first gained
// a0^2/(2J) = 3.1 m/s; now at most kMaxBrakeSpeedGain_m_s). A no-op below the free acceleration.
class AccelerationRelease {
 public:
  void plan(const control::Demand& state, double jerk_m_s3);
  control::Demand at(double t_s) const;
  double duration_s() const { return duration_s_; }

 private:
  control::Demand start_;
  double jerk_m_s3_ = 0.0;
  double duration_s_ = 0.0;
};

class BrakeProfile {
 public:
  // Plans from `state` (its jerk is ignored) with deceleration and jerk limits (> 0).
  void plan(const control::Demand& state, double deceleration_m_s2, double jerk_m_s3);
  // The demand `t_s` after the start; past the end, the end state.
  control::Demand at(double t_s) const;
  double duration_s() const { return times_[3]; }
  // The state at the end: at rest, unless the profile only took the acceleration off.
  const control::Demand& end() const { return knots_[3]; }

 private:
  std::array<double, 4> times_{};  // phase boundaries, times_[0] = 0
  std::array<double, 3> jerks_{};
  std::array<control::Demand, 4> knots_{};  // the state at each boundary
};

}  // namespace isa::motion
