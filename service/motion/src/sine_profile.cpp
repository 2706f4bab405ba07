#include "isa/motion/sine_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isa::motion {
namespace {

// The envelope and its first three time derivatives.
struct Envelope {
  double e = 1.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;
};

// s(x) = 10x^3 - 15x^4 + 6x^5 with x = t / length, for 0 <= t <= length.
Envelope smoothstep(double t_s, double length_s) {
  const double x = std::clamp(t_s / length_s, 0.0, 1.0);
  const double l = length_s;
  return {x * x * x * (10.0 + x * (-15.0 + 6.0 * x)), 30.0 * x * x * (1.0 - x) * (1.0 - x) / l,
          60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (l * l),
          60.0 * (1.0 - 6.0 * x + 6.0 * x * x) / (l * l * l)};
}

Envelope envelope(const SineSegment& s, double t_s) {
  if (s.fade_in_s > 0.0 && t_s < s.fade_in_s) return smoothstep(t_s, s.fade_in_s);
  if (s.length_s > 0.0 && s.fade_out_s > 0.0 && t_s > s.length_s - s.fade_out_s) {
    // e(t) = s((length - t) / fade_out): odd derivatives change sign.
    const Envelope r = smoothstep(s.length_s - t_s, s.fade_out_s);
    return {r.e, -r.d1, r.d2, -r.d3};
  }
  return {};
}

}  // namespace

control::Demand sine_demand(const SineSegment& s, double t_s) {
  const double t = s.length_s > 0.0 ? std::clamp(t_s, 0.0, s.length_s) : std::max(t_s, 0.0);
  const double w = 2.0 * std::numbers::pi * s.frequency_Hz;
  const double sn = std::sin(w * t);
  const double cs = std::cos(w * t);
  const Envelope e = envelope(s, t);
  const double a = s.amplitude_m;
  return {s.centre_m + a * e.e * sn, a * (e.d1 * sn + e.e * w * cs),
          a * (e.d2 * sn + 2.0 * e.d1 * w * cs - e.e * w * w * sn),
          a * (e.d3 * sn + 3.0 * e.d2 * w * cs - 3.0 * e.d1 * w * w * sn - e.e * w * w * w * cs)};
}

double whole_periods_s(double frequency_Hz, double min_s) {
  return std::max(1.0, std::ceil(min_s * frequency_Hz - 1e-9)) / frequency_Hz;
}

}  // namespace isa::motion
