#include "isa/motion/frequency_response.hpp"

#include <cmath>

namespace isa::motion {
namespace {

struct Phasor {
  double re, im;  // a (sin) and b (cos) of a sin(w t) + b cos(w t)
};

// Solves the 3x3 symmetric normal equations by Cramer's rule for the sin and cos terms.
struct NormalMatrix {
  double ss, sc, s1, cc, c1, n;
  double det() const {
    return ss * (cc * n - c1 * c1) - sc * (sc * n - c1 * s1) + s1 * (sc * c1 - cc * s1);
  }
  Phasor solve(double xs, double xc, double x1, double d) const {
    const double a = xs * (cc * n - c1 * c1) - sc * (xc * n - c1 * x1) + s1 * (xc * c1 - cc * x1);
    const double b = ss * (xc * n - x1 * c1) - xs * (sc * n - c1 * s1) + s1 * (sc * x1 - xc * s1);
    return {a / d, b / d};
  }
};

}  // namespace

void FrequencyResponseFit::reset(double omega_rad_s, double offset_m) {
  *this = FrequencyResponseFit{};
  omega_ = omega_rad_s;
  offset_m_ = offset_m;
}

void FrequencyResponseFit::add(double t_s, double demand_m, double measured_m) {
  const double s = std::sin(omega_ * t_s);
  const double c = std::cos(omega_ * t_s);
  const double d = demand_m - offset_m_;
  const double y = measured_m - offset_m_;
  ++samples_;
  ss_ += s * s;
  sc_ += s * c;
  cc_ += c * c;
  s1_ += s;
  c1_ += c;
  ds_ += d * s;
  dc_ += d * c;
  d1_ += d;
  ys_ += y * s;
  yc_ += y * c;
  y1_ += y;
}

FrequencyResponseFit::Result FrequencyResponseFit::result() const {
  const NormalMatrix m{ss_, sc_, s1_, cc_, c1_, static_cast<double>(samples_)};
  const double det = m.det();
  if (samples_ < 4 || !(std::abs(det) > 0.0)) return {};
  const Phasor demand = m.solve(ds_, dc_, d1_, det);
  const Phasor measured = m.solve(ys_, yc_, y1_, det);
  const double demand_sq = demand.re * demand.re + demand.im * demand.im;
  if (!(demand_sq > 0.0)) return {};
  // H = measured / demand = measured * conj(demand) / |demand|^2.
  const double re = (measured.re * demand.re + measured.im * demand.im) / demand_sq;
  const double im = (measured.im * demand.re - measured.re * demand.im) / demand_sq;
  return {std::hypot(re, im), std::atan2(im, re), true};
}

}  // namespace isa::motion
