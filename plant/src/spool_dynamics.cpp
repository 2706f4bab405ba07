#include "isa/plant/spool_dynamics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace isa::plant {

SpoolDynamics::SpoolDynamics(const ServovalveParams& params, double step_s)
    : wn_(params.natural_frequency_rad_s),
      zeta_(params.damping_ratio),
      rate_limit_(params.rate_limit_m_s),
      step_s_(step_s),
      phi_step_(transition(step_s)) {}

Eigen::Matrix2d SpoolDynamics::transition(double tau) const {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -wn_ * wn_, -2.0 * zeta_ * wn_;
  a *= tau;
  int squarings = 0;
  while (a.lpNorm<Eigen::Infinity>() > 0.5) {
    a *= 0.5;
    ++squarings;
  }
  Eigen::Matrix2d phi = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d term = Eigen::Matrix2d::Identity();
  for (int k = 1; k <= 14; ++k) {  // |a| <= 0.5: the series is exact to rounding by k = 14
    term = term * a / k;
    phi += term;
  }
  for (int i = 0; i < squarings; ++i) phi = phi * phi;
  return phi;
}

void SpoolDynamics::linear(double& x, double& v, double u, const Eigen::Matrix2d& phi) const {
  // Error coordinates e = x - u make the held-input system homogeneous.
  const Eigen::Vector2d next = phi * Eigen::Vector2d(x - u, v);
  x = next[0] + u;
  v = next[1];
}

void SpoolDynamics::advance(double& x, double& v, double u) const {
  double remaining = step_s_;
  bool released = false;  // just left the rate limit: rounding must not re-enter it
  for (int phase = 0; phase < 4 && remaining > 0.0; ++phase) {  // at most a few switches
    const double a = acceleration(x, v, u);
    if (!released && std::abs(v) >= rate_limit_ && a * v > 0.0) {
      // Rate limited: constant velocity until the unconstrained acceleration turns against
      // the motion, at x = u - 2 zeta v / w.
      v = std::copysign(rate_limit_, v);
      const double t_exit = std::max((u - 2.0 * zeta_ * v / wn_ - x) / v, 0.0);
      if (t_exit >= remaining) {
        x += v * remaining;
        return;
      }
      x += v * t_exit;
      remaining -= t_exit;
      released = true;
      continue;
    }
    double x1 = x;
    double v1 = v;
    linear(x1, v1, u, remaining == step_s_ ? phi_step_ : transition(remaining));
    if (std::abs(v1) <= rate_limit_ || released) {
      x = x1;
      v = std::clamp(v1, -rate_limit_, rate_limit_);
      return;
    }
    // Reaches the rate limit inside the step: locate the entry by the local cubic expansion
    // v(t) = v + a t + j t^2 / 2 (the step is short against 1/w), then saturate.
    const double target = std::copysign(rate_limit_, v1);
    const double jerk = -wn_ * wn_ * v - 2.0 * zeta_ * wn_ * a;
    double t = std::abs(a) > 0.0 ? (target - v) / a : 0.0;
    for (int i = 0; i < 3; ++i) t -= (v + a * t + 0.5 * jerk * t * t - target) / (a + jerk * t);
    t = std::clamp(t, 0.0, remaining);
    x += v * t + 0.5 * a * t * t + jerk * t * t * t / 6.0;
    v = target;
    remaining -= t;
  }
  x += v * remaining;  // phase budget spent (rounding at a switch): finish at constant rate
}

}  // namespace isa::plant
