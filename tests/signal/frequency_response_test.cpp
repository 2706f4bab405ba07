// The streaming sine fit and the sweep's crossings on analytic signals: gain and phase exact
// with an offset and a drift of the mean, whatever the samples per period; the bandwidth and
// -90 deg frequency of known systems (within 1%) through the whole chain (sampled responses
// with a decaying transient, the fit over whole cycles, the crossing); no allocation.
#include "isa/signal/frequency_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <iostream>
#include <numbers>
#include <vector>

#include "allocation_counter.hpp"
#include "isa/signal/frequency_response_fit.hpp"

namespace isa::signal {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-4;  // the control period

// 37 Hz at 10 kHz: 270.27 samples per period, 10 periods. The measured signal has an offset
// and a drift of 0.1 m/s (the piston's mean moving while it is measured): with the drift
// regressor both are absorbed exactly; without it the drift leaks into the phasor (checked
// once: gain 1.41 instead of 0.6, phase off by 18 deg).
TEST(FrequencyResponseFit, ExactWithOffsetAndDrift) {
  const double f = 37.0, w = 2.0 * kPi * f, centre = 0.05;
  FrequencyResponseFit fit;
  fit.reset(w, centre);
  for (int i = 1000; i < 1000 + static_cast<int>(10.0 / f / kDt); ++i) {
    const double t = i * kDt;
    const double demand = centre + 1e-3 * std::sin(w * t);
    const double measured = centre + 3e-4 + 0.1 * (t - 0.1) + 0.6e-3 * std::sin(w * t - 0.7);
    fit.add(t, demand, measured);
  }
  const FrequencyResponseFit::Result r = fit.result();
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.gain, 0.6, 1e-9);
  EXPECT_NEAR(r.phase_rad, -0.7, 1e-9);
}

TEST(FrequencyResponseFit, InvalidWithoutEnoughSamplesOrADemand) {
  FrequencyResponseFit fit;
  fit.reset(2.0 * kPi * 10.0, 0.05);
  EXPECT_FALSE(fit.result().valid);  // no sample
  for (int i = 0; i < 4; ++i) fit.add(i * kDt, 0.05 + 1e-3 * i, 0.05);
  EXPECT_FALSE(fit.result().valid);  // four samples, four regressors: nothing left to fit
  fit.reset(2.0 * kPi * 10.0, 0.05);
  for (int i = 0; i < 2000; ++i) fit.add(i * kDt, 0.05, 0.05 + 1e-3 * std::sin(0.0628 * i));
  EXPECT_FALSE(fit.result().valid);  // the demand has no sine to compare with
}

// The RT path (the service's SWEEP fits in its loop): reset, add and result allocate nothing.
TEST(FrequencyResponseFit, AllocatesNothing) {
  FrequencyResponseFit fit;
  const control::testing::AllocationCounter counter;
  fit.reset(2.0 * kPi * 20.0, 0.0);
  for (int i = 0; i < 5000; ++i) fit.add(i * kDt, std::sin(0.01 * i), std::cos(0.01 * i));
  EXPECT_TRUE(fit.result().valid);
  EXPECT_EQ(counter.allocations(), 0);
}

// A sweep of H(j w) through sampled responses: transient + steady state, fitted over whole
// cycles after settling, as the study does.
std::vector<FrequencyPoint> sweep(const std::function<std::complex<double>(double)>& h,
                                  double decay_s) {
  std::vector<FrequencyPoint> points;
  for (int k = 0; k < 25; ++k) {
    const double f = 5.0 * std::pow(10.0, k / 12.0), w = 2.0 * kPi * f;
    const std::complex<double> g = h(w);
    const double settle = std::max(0.05, 3.0 / f), end = settle + std::max(0.05, 4.0 / f);
    FrequencyResponseFit fit;
    fit.reset(w, 0.0);
    for (int i = 0; i * kDt < end - 0.5 * kDt; ++i) {
      const double s = i * kDt;
      if (s < settle) continue;
      fit.add(s, 1e-3 * std::sin(w * s),
              1e-3 * std::abs(g) * std::sin(w * s + std::arg(g)) + 2e-4 * std::exp(-s / decay_s));
    }
    const FrequencyResponseFit::Result r = fit.result();
    EXPECT_TRUE(r.valid);
    points.push_back({f, r.gain, r.phase_rad});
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

}  // namespace
}  // namespace isa::signal
