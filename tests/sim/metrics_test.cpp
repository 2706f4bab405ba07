// Metrics on analytic signals: a known second-order step response (rise, settling,
// overshoot exact to one sample) and the bandwidth and -90 deg frequency of known systems
// (within 1%) through the whole chain: sampled sine responses, least-squares fits, crossing.
#include "isa/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

namespace isa::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-4;  // the control period: "one sample"

// Unit step response of wn^2 / (s^2 + 2 zeta wn s + wn^2).
double second_order_step(double t, double zeta, double wn) {
  if (t <= 0.0) return 0.0;
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

// Root of f in [a, b] (f(a), f(b) of opposite signs) to 1e-13 s.
double bisect(const std::function<double(double)>& f, double a, double b) {
  for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
    const double m = 0.5 * (a + b);
    ((f(a) < 0.0) == (f(m) < 0.0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

TEST(StepMetrics, SecondOrderStepExactToOneSample) {
  const double zeta = 0.4, wn = 2.0 * kPi * 25.0, t0 = 0.01, start = 0.048, amplitude = 0.004;
  const auto g = [&](double t) { return second_order_step(t, zeta, wn); };
  std::vector<double> t, y;
  for (int i = 0; i <= 4000; ++i) {
    t.push_back(i * kDt);
    y.push_back(start + amplitude * g(t.back() - t0));
  }
  const StepMetrics m = step_metrics(t, y, t0, start, amplitude);
  // Exact references from the continuous response.
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double t_peak = kPi / wd;
  const double t10 = bisect([&](double s) { return g(s) - 0.1; }, 0.0, t_peak);
  const double t90 = bisect([&](double s) { return g(s) - 0.9; }, 0.0, t_peak);
  const double overshoot = 100.0 * std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));
  // Last exit from the 2% band: scan back from the end on a fine grid, then bisect.
  double last = 0.0;
  for (double s = 0.39 - t0; s > 0.0; s -= 1e-6) {
    if (std::abs(g(s) - 1.0) > 0.02) {
      const double level = g(s) > 1.0 ? 1.02 : 0.98;
      last = bisect([&](double u) { return g(u) - level; }, s, s + 1e-6);
      break;
    }
  }
  EXPECT_NEAR(m.rise_time_s, t90 - t10, kDt);
  EXPECT_NEAR(m.settling_time_s, last, kDt);
  EXPECT_NEAR(m.overshoot_pct, overshoot, 100.0 * (g(t_peak) - g(t_peak - kDt)) + 1e-9);
  EXPECT_TRUE(m.settled);
  EXPECT_LT(m.final_peak_to_peak_m, 1e-9);
  std::cout << "rise " << m.rise_time_s << " (exact " << t90 - t10 << "), settling "
            << m.settling_time_s << " (exact " << last << "), overshoot " << m.overshoot_pct
            << " % (exact " << overshoot << ")\n";
}

TEST(StepMetrics, NegativeStepAndUnsettledRecord) {
  std::vector<double> t, y;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(i * kDt);
    y.push_back(0.05 - 0.01 * second_order_step(t.back(), 0.7, 2.0 * kPi * 30.0));
  }
  const StepMetrics m = step_metrics(t, y, 0.0, 0.05, -0.01);
  EXPECT_GT(m.rise_time_s, 0.0);
  EXPECT_LT(m.overshoot_pct, 5.0);
  // A record that ends outside the band is not settled.
  std::vector<double> y_osc;
  for (double s : t) y_osc.push_back(0.05 + 0.01 + 1e-3 * std::cos(2.0 * kPi * 50.0 * s));
  const StepMetrics osc = step_metrics(t, y_osc, 0.0, 0.05, 0.01, 0.05);
  EXPECT_FALSE(osc.settled);
  EXPECT_NEAR(osc.final_peak_to_peak_m, 2e-3, 1e-5);
}

// The instability criterion's second part: a slow decay has no reversals, an oscillation has.
TEST(Reversals, DecayVersusOscillation) {
  std::vector<double> decay, oscillation, dither;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * kDt;
    decay.push_back(50e-6 * std::exp(-t / 0.05));
    oscillation.push_back(3e-6 * std::sin(2.0 * kPi * 40.0 * t));
    dither.push_back(0.4e-6 * std::sin(2.0 * kPi * 300.0 * t));
  }
  EXPECT_EQ(count_reversals(decay, kReversalHysteresis_m), 0);
  EXPECT_GE(count_reversals(oscillation, kReversalHysteresis_m), 7);  // 4 cycles in 100 ms
  EXPECT_EQ(count_reversals(dither, kReversalHysteresis_m), 0);  // 0.8 um p-p: below the hysteresis
}

// The whole criterion on three 300 ms records: a sustained limit cycle, a decaying ring and
// a slow creep.
TEST(InstabilityCriterion, SustainedVersusDecayingVersusCreep) {
  const auto record = [](const std::function<double(double)>& y) {
    std::vector<double> t, v;
    for (int i = 0; i <= 3000; ++i) {
      t.push_back(i * kDt);
      v.push_back(0.048 + 0.004 * (t.back() >= 0.01) + y(t.back()));
    }
    return step_metrics(t, v, 0.01, 0.048, 0.004);
  };
  const StepMetrics cycle = record([](double t) { return 10e-6 * std::sin(2.0 * kPi * 60.0 * t); });
  const StepMetrics ring = record([](double t) {
    return 300e-6 * std::exp(-t / 0.06) * std::sin(2.0 * kPi * 30.0 * t);  // halves in 42 ms
  });
  const StepMetrics creep = record([](double t) { return -400e-6 * std::exp(-t / 0.2); });
  EXPECT_TRUE(is_unstable(cycle));
  EXPECT_FALSE(is_unstable(ring));
  EXPECT_GT(ring.final_peak_to_peak_m, kSustainedOscillation_m);  // fails the p-p test alone
  EXPECT_FALSE(is_unstable(creep));
  EXPECT_GT(creep.final_peak_to_peak_m, kSustainedOscillation_m);
}

TEST(FitSinusoid, RecoversAmplitudeAndPhaseWithOffsetAndDrift) {
  std::vector<double> t, x;
  const double f = 37.0;
  for (int i = 0; i < 5000; ++i) {
    t.push_back(i * kDt);
    x.push_back(0.03 + 0.1 * t.back() + 1.5e-3 * std::sin(2.0 * kPi * f * t.back() - 0.7));
  }
  const Sinusoid s = fit_sinusoid(t, x, f, 0.1, 0.1 + 10.0 / f);
  EXPECT_NEAR(s.amplitude, 1.5e-3, 1e-9);
  EXPECT_NEAR(s.phase_rad, -0.7, 1e-6);
}

// A sweep of H(j w) through sampled responses: transient + steady state, fitted over whole
// cycles after settling, as the runner does.
std::vector<FrequencyPoint> sweep(const std::function<std::complex<double>(double)>& h,
                                  double decay_s) {
  std::vector<FrequencyPoint> points;
  for (int k = 0; k < 25; ++k) {
    const double f = 5.0 * std::pow(10.0, k / 12.0);
    const std::complex<double> g = h(2.0 * kPi * f);
    std::vector<double> t, y, r;
    const double settle = std::max(0.05, 3.0 / f), end = settle + std::max(0.05, 4.0 / f);
    for (int i = 0; i * kDt < end; ++i) {
      const double s = i * kDt, w = 2.0 * kPi * f;
      t.push_back(s);
      r.push_back(1e-3 * std::sin(w * s));
      y.push_back(1e-3 * std::abs(g) * std::sin(w * s + std::arg(g)) +
                  2e-4 * std::exp(-s / decay_s));
    }
    const Sinusoid sy = fit_sinusoid(t, y, f, settle, end - 0.5 * kDt);
    const Sinusoid sr = fit_sinusoid(t, r, f, settle, end - 0.5 * kDt);
    points.push_back(
        {f, sy.amplitude / sr.amplitude, std::remainder(sy.phase_rad - sr.phase_rad, 2.0 * kPi)});
  }
  unwrap_phase(points);
  return points;
}

TEST(Bandwidth, SecondOrderSystemWithinOnePercent) {
  const double zeta = 0.6, wn = 2.0 * kPi * 40.0;
  const auto h = [&](double w) {
    const std::complex<double> s(0.0, w);
    return wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
  };
  // Exact -3 dB: |H|^2 = 10^-0.3, a quadratic in (w/wn)^2.
  const double b = 4.0 * zeta * zeta - 2.0, c = 1.0 - std::pow(10.0, 0.3);
  const double u = (-b + std::sqrt(b * b - 4.0 * c)) / 2.0;
  const double exact_hz = std::sqrt(u) * wn / (2.0 * kPi);
  const std::vector<FrequencyPoint> points = sweep(h, 0.01);
  const auto bw = bandwidth_hz(points);
  ASSERT_TRUE(bw.has_value());
  EXPECT_NEAR(*bw, exact_hz, 0.01 * exact_hz);
  const auto f90 = phase_crossing_hz(points, -kPi / 2.0);
  ASSERT_TRUE(f90.has_value());
  EXPECT_NEAR(*f90, 40.0, 0.4);  // a second-order lag passes -90 deg at wn
  const auto p50 = phase_at_hz(points, 50.0);
  ASSERT_TRUE(p50.has_value());
  EXPECT_NEAR(*p50, std::arg(h(2.0 * kPi * 50.0)), 0.02);
  std::cout << "second order: -3 dB " << *bw << " Hz (exact " << exact_hz << "), -90 deg " << *f90
            << " Hz (exact 40)\n";
}

TEST(Bandwidth, FirstOrderLagAndNoCrossingInRange) {
  const double fc = 30.0;
  const auto h = [&](double w) { return 1.0 / std::complex<double>(1.0, w / (2.0 * kPi * fc)); };
  const double exact_hz = fc * std::sqrt(std::pow(10.0, 0.3) - 1.0);
  const auto bw = bandwidth_hz(sweep(h, 0.005));
  ASSERT_TRUE(bw.has_value());
  EXPECT_NEAR(*bw, exact_hz, 0.01 * exact_hz);
  const auto flat = [](double) { return std::complex<double>(1.0, 0.0); };
  EXPECT_FALSE(bandwidth_hz(sweep(flat, 0.01)).has_value());
}

TEST(ForceLimit, OneMillimetreAt77Kilograms) {
  // m (2 pi f)^2 A = F: 7260 N, 77 kg, 1 mm -> 48.87 Hz; at the -3 dB amplitude 58.1 Hz.
  EXPECT_NEAR(force_limited_frequency_hz(7260.0, 77.0, 1e-3), 48.87, 0.01);
  EXPECT_NEAR(force_limited_frequency_hz(7260.0, 77.0, 1e-3 / std::sqrt(2.0)), 58.12, 0.01);
}

}  // namespace
}  // namespace isa::sim
