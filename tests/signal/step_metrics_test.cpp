// Step metrics on analytic signals: a known second-order step response (rise, settling,
// overshoot exact to one sample), reversals, and the instability criterion.
#include "isa/signal/step_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

namespace isa::signal {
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

}  // namespace
}  // namespace isa::signal
