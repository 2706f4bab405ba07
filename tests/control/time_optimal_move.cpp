#include "time_optimal_move.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace isa::control::testing {
namespace {

// The fastest change of velocity by w >= 0 with acceleration limit a and jerk j.
double velocity_change_s(double w, double a, double j) {
  return w >= a * a / j ? w / a + a / j : 2.0 * std::sqrt(w / j);
}

// Distance covered by accelerating to w and decelerating back at once.
double distance_without_cruise_m(double w, const MoveLimits& m) {
  const double j = m.jerk_m_s3;
  return 0.5 * w *
         (velocity_change_s(w, m.accelerating_m_s2, j) +
          velocity_change_s(w, m.decelerating_m_s2, j));
}

}  // namespace

MoveLimits move_limits(double distance_m, const MotionLimits& l) {
  if (distance_m >= 0.0) {
    return {l.max_velocity_m_s, l.max_acceleration_m_s2, -l.min_acceleration_m_s2, l.jerk_m_s3};
  }
  return {-l.min_velocity_m_s, -l.min_acceleration_m_s2, l.max_acceleration_m_s2, l.jerk_m_s3};
}

double time_optimal_rest_to_rest_s(double distance_m, const MotionLimits& limits) {
  const MoveLimits m = move_limits(distance_m, limits);
  const double d = std::abs(distance_m);
  const double v = m.velocity_m_s, j = m.jerk_m_s3;
  const double a1 = m.accelerating_m_s2, a2 = m.decelerating_m_s2;
  const auto profile_s = [&](double w) {
    return velocity_change_s(w, a1, j) + velocity_change_s(w, a2, j);
  };
  // The velocity limit reached: cruise for the rest of the distance.
  if (distance_without_cruise_m(v, m) <= d)
    return profile_s(v) + (d - distance_without_cruise_m(v, m)) / v;
  // Otherwise the peak w < v solves S(w) = d. With a_s <= a_l, S has three pieces:
  const double a_s = std::min(a1, a2), a_l = std::max(a1, a2);
  double w = 0.0;
  if (d <= distance_without_cruise_m(a_s * a_s / j, m)) {
    // Neither acceleration limit reached: S = 2 w^(3/2) / sqrt(j).
    w = std::pow(d * std::sqrt(j) / 2.0, 2.0 / 3.0);
  } else if (d <= distance_without_cruise_m(a_l * a_l / j, m)) {
    // Only a_s reached: S = (w/2)(w/a_s + a_s/j + 2 sqrt(w/j)); with q = sqrt(w),
    // 2 a_s S = (q^2 + c q)^2, c = a_s/sqrt(j), so q^2 + c q = sqrt(2 a_s d).
    const double c = a_s / std::sqrt(j);
    const double q = 0.5 * (-c + std::sqrt(c * c + 4.0 * std::sqrt(2.0 * a_s * d)));
    w = q * q;
  } else {
    // Both reached: S = (w/2)(w (1/a1 + 1/a2) + (a1 + a2)/j), a quadratic in w.
    const double qa = 0.5 * (1.0 / a1 + 1.0 / a2), qb = 0.5 * (a1 + a2) / j;
    w = (-qb + std::sqrt(qb * qb + 4.0 * qa * d)) / (2.0 * qa);
  }
  return profile_s(w);
}

double brute_force_rest_to_rest_s(double distance_m, const MotionLimits& l, double h) {
  const double j = l.jerk_m_s3;
  const double a_step = j * h, v_step = 0.5 * j * h * h;
  // Lattice indices within the limits (the extremes of velocity and acceleration inside a
  // step are at its ends: the acceleration is linear and changes sign only at a step's end).
  const int i_min = static_cast<int>(std::ceil(l.min_acceleration_m_s2 / a_step - 1e-9));
  const int i_max = static_cast<int>(std::floor(l.max_acceleration_m_s2 / a_step + 1e-9));
  const int k_min = static_cast<int>(std::ceil(l.min_velocity_m_s / v_step - 1e-9));
  const int k_max = static_cast<int>(std::floor(l.max_velocity_m_s / v_step + 1e-9));
  const int n_i = i_max - i_min + 1, n_k = k_max - k_min + 1;
  const double sign = distance_m >= 0.0 ? 1.0 : -1.0;
  const double unreachable = -std::numeric_limits<double>::infinity();
  std::vector<double> best(static_cast<std::size_t>(n_i) * n_k, unreachable);
  std::vector<double> next(best.size());
  const auto at = [&](int i, int k) {
    return static_cast<std::size_t>(i - i_min) * n_k + static_cast<std::size_t>(k - k_min);
  };
  best[at(0, 0)] = 0.0;
  int k_lo = 0, k_hi = 0;  // the velocity indices reached so far
  for (int n = 1; n < 1000000; ++n) {
    std::fill(next.begin(), next.end(), unreachable);
    int new_lo = k_max, new_hi = k_min;
    for (int i = i_min; i <= i_max; ++i) {
      const double a = i * a_step;
      for (int k = k_lo; k <= k_hi; ++k) {
        const double p = best[at(i, k)];
        if (p == unreachable) continue;
        const double v = k * v_step;
        for (int u = -1; u <= 1; ++u) {
          const int i2 = i + u, k2 = k + 2 * i + u;
          if (i2 < i_min || i2 > i_max || k2 < k_min || k2 > k_max) continue;
          const double p2 = p + sign * (v * h + 0.5 * a * h * h + u * j * h * h * h / 6.0);
          double& slot = next[at(i2, k2)];
          if (p2 > slot) {
            slot = p2;
            new_lo = std::min(new_lo, k2);
            new_hi = std::max(new_hi, k2);
          }
        }
      }
    }
    best.swap(next);
    k_lo = new_lo;
    k_hi = new_hi;
    if (best[at(0, 0)] >= std::abs(distance_m)) return n * h;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace isa::control::testing
