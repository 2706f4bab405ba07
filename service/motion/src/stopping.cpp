#include "isa/motion/stopping.hpp"

#include <algorithm>
#include <cmath>

namespace isa::motion {
namespace {

// Exact integration with the jerk held.
control::Demand advance(const control::Demand& s, double jerk, double t) {
  return {
      s.position_m + s.velocity_m_s * t + s.acceleration_m_s2 * t * t / 2 + jerk * t * t * t / 6,
      s.velocity_m_s + s.acceleration_m_s2 * t + jerk * t * t / 2, s.acceleration_m_s2 + jerk * t,
      jerk};
}

}  // namespace

double release_jerk_m_s3(double acceleration_m_s2, double deceleration_m_s2, double jerk_m_s3) {
  const double free =
      std::max(deceleration_m_s2, std::sqrt(2.0 * jerk_m_s3 * kMaxBrakeSpeedGain_m_s));
  const double ratio = acceleration_m_s2 / free;
  return jerk_m_s3 * std::max(1.0, ratio * ratio);
}

void AccelerationRelease::plan(const control::Demand& state, double jerk_m_s3) {
  start_ = state;
  start_.jerk_m_s3 = 0.0;
  const double a = state.acceleration_m_s2;
  const double free = std::sqrt(2.0 * jerk_m_s3 * kMaxBrakeSpeedGain_m_s);
  if (std::abs(a) <= free) {
    duration_s_ = 0.0;
    jerk_m_s3_ = 0.0;
    return;
  }
  const double j = release_jerk_m_s3(a, 0.0, jerk_m_s3);
  jerk_m_s3_ = -std::copysign(j, a);
  duration_s_ = std::abs(a) / j;
}

control::Demand AccelerationRelease::at(double t_s) const {
  if (t_s < duration_s_) return advance(start_, jerk_m_s3_, std::max(t_s, 0.0));
  control::Demand end = advance(start_, jerk_m_s3_, duration_s_);
  end.acceleration_m_s2 = duration_s_ > 0.0 ? 0.0 : start_.acceleration_m_s2;
  end.jerk_m_s3 = 0.0;
  if (t_s > duration_s_) {  // on at the end's velocity
    const double extra = t_s - duration_s_;
    end.position_m += end.velocity_m_s * extra + end.acceleration_m_s2 * extra * extra / 2;
    end.velocity_m_s += end.acceleration_m_s2 * extra;
  }
  return end;
}

void BrakeProfile::plan(const control::Demand& state, double deceleration_m_s2, double jerk_m_s3) {
  // Normalised so that the motion to brake is positive.
  const double sign = state.velocity_m_s != 0.0 ? std::copysign(1.0, state.velocity_m_s)
                                                : (state.acceleration_m_s2 < 0.0 ? -1.0 : 1.0);
  const double v = sign * state.velocity_m_s;
  const double a = sign * state.acceleration_m_s2;
  const double d = deceleration_m_s2;
  // A large acceleration (a fast sine's) is taken off with the jerk raised so that the speed
  // it adds meanwhile stays within what an acceleration of max(D, the free one) adds.
  const double j = release_jerk_m_s3(a, d, jerk_m_s3);
  std::array<double, 3> durations{};
  std::array<double, 3> jerks{};
  const bool comes_to_rest = !(a < 0.0 && v < a * a / (2 * j));
  if (!comes_to_rest) {
    durations = {-a / j, 0.0, 0.0};  // too hard already: take the acceleration off
    jerks = {j, 0.0, 0.0};
  } else {
    double peak = d;
    double hold = a >= -d ? (v + a * a / (2 * j) - d * d / j) / d : (v - a * a / (2 * j)) / d;
    if (hold < 0.0) {
      hold = 0.0;
      peak = std::sqrt(j * v + a * a / 2);
    }
    durations = {std::abs(a + peak) / j, hold, peak / j};
    jerks = {a > -peak ? -j : j, 0.0, j};
  }
  knots_[0] = state;
  knots_[0].jerk_m_s3 = 0.0;
  times_[0] = 0.0;
  for (int i = 0; i < 3; ++i) {
    jerks_[i] = sign * jerks[i];
    knots_[i + 1] = advance(knots_[i], jerks_[i], durations[i]);
    times_[i + 1] = times_[i] + durations[i];
  }
  // The end as planned: exactly at rest (no rounding residue) unless only the acceleration
  // was taken off.
  knots_[3].acceleration_m_s2 = 0.0;
  knots_[3].jerk_m_s3 = 0.0;
  if (comes_to_rest) knots_[3].velocity_m_s = 0.0;
}

control::Demand BrakeProfile::at(double t_s) const {
  if (t_s >= times_[3]) return knots_[3];
  int i = 0;
  while (i < 2 && t_s >= times_[i + 1]) ++i;
  return advance(knots_[i], jerks_[i], std::max(t_s - times_[i], 0.0));
}

}  // namespace isa::motion
