#include "isa/sim/metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace isa::sim {
namespace {

// Time at which the straight line through (t0, f0), (t1, f1) reaches `level`.
double crossing(double t0, double f0, double t1, double f1, double level) {
  if (f1 == f0) return t1;
  return t0 + (level - f0) * (t1 - t0) / (f1 - f0);
}

// Peak-to-peak of y over [t0, t1) after removing its least-squares straight line.
double detrended_peak_to_peak(const std::vector<double>& t, const std::vector<double>& y, double t0,
                              double t1) {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] >= t1) continue;
    n += 1;
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  if (n < 2) return 0.0;
  const double det = n * stt - st * st;
  const double slope = det != 0.0 ? (n * sty - st * sy) / det : 0.0;
  const double offset = (sy - slope * st) / n;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] >= t1) continue;
    const double r = y[i] - (offset + slope * t[i]);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return hi - lo;
}

}  // namespace

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y,
                         double step_time_s, double start_m, double amplitude_m, double tail_s) {
  if (t.size() != y.size() || t.size() < 2 || amplitude_m == 0.0) {
    throw std::invalid_argument("step_metrics: need >= 2 samples and a non-zero amplitude");
  }
  const auto fraction = [&](std::size_t i) { return (y[i] - start_m) / amplitude_m; };
  StepMetrics m;
  double t10 = NAN, t90 = NAN, peak = 0.0;
  std::size_t last_out = 0;
  bool any_out = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < step_time_s) continue;
    const double f = fraction(i);
    if (i > 0) {
      const double f0 = fraction(i - 1);
      if (std::isnan(t10) && f >= 0.1) t10 = f0 < 0.1 ? crossing(t[i - 1], f0, t[i], f, 0.1) : t[i];
      if (std::isnan(t90) && f >= 0.9) t90 = f0 < 0.9 ? crossing(t[i - 1], f0, t[i], f, 0.9) : t[i];
    }
    if (std::abs(f - 1.0) > 0.02) {
      last_out = i;
      any_out = true;
    }
    peak = std::max(peak, f);
  }
  m.rise_time_s = t90 - t10;
  m.overshoot_pct = std::max(0.0, (peak - 1.0) * 100.0);
  if (!any_out) {
    m.settling_time_s = 0.0;
    m.settled = true;
  } else if (last_out + 1 >= t.size()) {
    m.settling_time_s = NAN;
    m.settled = false;
  } else {
    const double f0 = fraction(last_out), f1 = fraction(last_out + 1);
    const double level = f0 > 1.0 ? 1.02 : 0.98;
    m.settling_time_s = crossing(t[last_out], f0, t[last_out + 1], f1, level) - step_time_s;
    m.settled = true;
  }
  const double window_start = t.back() - tail_s;
  double lo = INFINITY, hi = -INFINITY;
  std::vector<double> tail;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < window_start) continue;
    lo = std::min(lo, y[i]);
    hi = std::max(hi, y[i]);
    tail.push_back(y[i]);
  }
  m.final_peak_to_peak_m = hi - lo;
  m.final_reversals = count_reversals(tail, kReversalHysteresis_m);
  m.final_detrended_peak_to_peak_m = detrended_peak_to_peak(t, y, window_start, t.back() + 1.0);
  m.previous_detrended_peak_to_peak_m =
      detrended_peak_to_peak(t, y, window_start - tail_s, window_start);
  return m;
}

bool is_unstable(const StepMetrics& m) {
  return m.final_peak_to_peak_m > kSustainedOscillation_m && m.final_reversals >= kMinReversals &&
         m.final_detrended_peak_to_peak_m > kDecayRatio * m.previous_detrended_peak_to_peak_m;
}

int count_reversals(const std::vector<double>& x, double hysteresis) {
  if (x.empty()) return 0;
  int reversals = 0;
  int direction = 0;  // +1 rising, -1 falling, 0 not yet known
  double extreme = x.front();
  double low = x.front(), high = x.front();
  for (double v : x) {
    if (direction == 0) {
      low = std::min(low, v);
      high = std::max(high, v);
      if (high - low > hysteresis) {
        direction = v >= high ? 1 : -1;
        extreme = v;
      }
      continue;
    }
    if ((direction > 0 && v > extreme) || (direction < 0 && v < extreme)) {
      extreme = v;
    } else if (std::abs(v - extreme) > hysteresis) {
      ++reversals;
      direction = -direction;
      extreme = v;
    }
  }
  return reversals;
}

Sinusoid fit_sinusoid(const std::vector<double>& t, const std::vector<double>& x,
                      double frequency_hz, double t_begin, double t_end) {
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const double t_mid = 0.5 * (t_begin + t_end);
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < t.size() && i < x.size(); ++i) {
    if (t[i] < t_begin || t[i] >= t_end) continue;
    Eigen::Vector4d row;
    row << 1.0, t[i] - t_mid, std::cos(w * t[i]), std::sin(w * t[i]);
    normal += row * row.transpose();
    rhs += row * x[i];
    ++count;
  }
  if (count < 8) throw std::invalid_argument("fit_sinusoid: fewer than 8 samples in the window");

  const Eigen::Vector4d c = normal.ldlt().solve(rhs);
  const double a = c(2), b = c(3);  // a cos + b sin = A sin(wt + p): b = A cos p, a = A sin p
  return {std::hypot(a, b), std::atan2(a, b)};
}

double FrequencyPoint::gain_dB() const {
  return 20.0 * std::log10(gain);
}

void unwrap_phase(std::vector<FrequencyPoint>& points) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    double p = points[i].phase_rad;
    while (p - points[i - 1].phase_rad > std::numbers::pi) p -= 2.0 * std::numbers::pi;
    while (p - points[i - 1].phase_rad < -std::numbers::pi) p += 2.0 * std::numbers::pi;
    points[i].phase_rad = p;
  }
}

namespace {

template <typename Value>
std::optional<double> first_fall_through(const std::vector<FrequencyPoint>& points, double level,
                                         Value value) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double v0 = value(points[i - 1]), v1 = value(points[i]);
    if (v0 >= level && v1 < level) {
      const double l0 = std::log(points[i - 1].frequency_hz);
      const double l1 = std::log(points[i].frequency_hz);
      return std::exp(l0 + (level - v0) * (l1 - l0) / (v1 - v0));
    }
  }
  if (!points.empty() && value(points.front()) < level) return points.front().frequency_hz;
  return std::nullopt;
}

}  // namespace

std::optional<double> bandwidth_hz(const std::vector<FrequencyPoint>& points, double level_dB) {
  return first_fall_through(points, level_dB, [](const FrequencyPoint& p) { return p.gain_dB(); });
}

std::optional<double> phase_crossing_hz(const std::vector<FrequencyPoint>& points,
                                        double phase_rad) {
  return first_fall_through(points, phase_rad, [](const FrequencyPoint& p) { return p.phase_rad; });
}

std::optional<double> phase_at_hz(const std::vector<FrequencyPoint>& points, double frequency_hz) {
  for (std::size_t i = 1; i < points.size(); ++i) {
    const double f0 = points[i - 1].frequency_hz, f1 = points[i].frequency_hz;
    if (frequency_hz >= f0 && frequency_hz <= f1) {
      const double s = std::log(frequency_hz / f0) / std::log(f1 / f0);
      return points[i - 1].phase_rad + s * (points[i].phase_rad - points[i - 1].phase_rad);
    }
  }
  return std::nullopt;
}

double force_limited_frequency_hz(double max_force_N, double mass_kg, double amplitude_m) {
  return std::sqrt(max_force_N / (mass_kg * amplitude_m)) / (2.0 * std::numbers::pi);
}

}  // namespace isa::sim
