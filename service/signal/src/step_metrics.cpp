#include "isa/signal/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isa::signal {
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

}  // namespace isa::signal
