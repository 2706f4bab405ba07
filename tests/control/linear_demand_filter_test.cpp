// Four-pole linear demand filter: analytic step response and derivatives, any period,
// re-initialisation at a demand state, bad input, validation, no allocation.
#include "isa/control/linear_demand_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"
#include "closed_loop.hpp"

namespace isa::control {
namespace {

constexpr double kStart = 0.048;
constexpr double kStep = 0.004;

// Largest deviation from the analytic response, each derivative relative to its scale A w^k.
struct Deviation {
  double position = 0.0, velocity = 0.0, acceleration = 0.0, jerk = 0.0;
};

void accumulate(Deviation& dev, const Demand& got, const Demand& want, double w) {
  dev.position = std::max(dev.position, std::abs(got.position_m - want.position_m) / kStep);
  dev.velocity =
      std::max(dev.velocity, std::abs(got.velocity_m_s - want.velocity_m_s) / (kStep * w));
  dev.acceleration = std::max(
      dev.acceleration, std::abs(got.acceleration_m_s2 - want.acceleration_m_s2) / (kStep * w * w));
  dev.jerk = std::max(dev.jerk, std::abs(got.jerk_m_s3 - want.jerk_m_s3) / (kStep * w * w * w));
}

TEST(LinearDemandFilter, StepResponseIsTheAnalyticFourPoleResponse) {
  for (double hz : {10.0, 100.0}) {
    LinearDemandFilter filter(LinearDemandFilter::Params{hz});
    filter.reset(kStart);
    const double w = 2.0 * std::numbers::pi * hz;
    const double dt = 1e-4;
    Deviation dev;
    for (int i = 1; i <= 5000; ++i) {
      const Demand& got = filter.step(kStart + kStep, dt);
      accumulate(dev, got, testing::four_pole_step(i * dt, kStart, kStep, hz), w);
    }
    std::printf(
        "%g Hz poles: max deviation / (A w^k): position %.1e, velocity %.1e, acceleration %.1e, "
        "jerk %.1e\n",
        hz, dev.position, dev.velocity, dev.acceleration, dev.jerk);
    EXPECT_LT(dev.position, 1e-10);
    EXPECT_LT(dev.velocity, 1e-9);
    EXPECT_LT(dev.acceleration, 1e-8);
    EXPECT_LT(dev.jerk, 1e-7);
    EXPECT_NEAR(filter.output().position_m, kStart + kStep, 1e-12);
  }
}

TEST(LinearDemandFilter, ExactForAnyPeriod) {
  // The discretisation is exact for a held input: irregular periods land on the same curve.
  LinearDemandFilter filter(LinearDemandFilter::Params{10.0});
  filter.reset(kStart);
  const double w = 2.0 * std::numbers::pi * 10.0;
  double t = 0.0;
  Deviation dev;
  for (int i = 0; i < 3000; ++i) {
    const double dt = (i % 3 == 0) ? 0.3e-4 : (i % 3 == 1 ? 1.1e-4 : 2.5e-4);
    t += dt;
    accumulate(dev, filter.step(kStart + kStep, dt),
               testing::four_pole_step(t, kStart, kStep, 10.0), w);
  }
  EXPECT_LT(dev.position, 1e-10);
  EXPECT_LT(dev.jerk, 1e-7);
}

TEST(LinearDemandFilter, DerivativesAreConsistent) {
  // Central differences of each output match the next derivative (to O(dt^2)).
  LinearDemandFilter filter(LinearDemandFilter::Params{10.0});
  filter.reset(kStart);
  const double dt = 1e-4;
  std::vector<Demand> out;
  for (int i = 0; i < 3000; ++i)
    out.push_back(filter.step(kStart + kStep * std::sin(i * 1e-3), dt));
  const double w = 2.0 * std::numbers::pi * 10.0;
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < out.size(); ++i) {
    const double v = (out[i + 1].position_m - out[i - 1].position_m) / (2 * dt);
    const double a = (out[i + 1].velocity_m_s - out[i - 1].velocity_m_s) / (2 * dt);
    const double j = (out[i + 1].acceleration_m_s2 - out[i - 1].acceleration_m_s2) / (2 * dt);
    worst = std::max({worst, std::abs(v - out[i].velocity_m_s) / (kStep * w),
                      std::abs(a - out[i].acceleration_m_s2) / (kStep * w * w),
                      std::abs(j - out[i].jerk_m_s3) / (kStep * w * w * w)});
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(LinearDemandFilter, ResetStartsAtAnyDemandState) {
  LinearDemandFilter filter(LinearDemandFilter::Params{10.0});
  const Demand state{0.031, 0.12, -3.5, 420.0};
  filter.reset(state);
  EXPECT_NEAR(filter.output().position_m, state.position_m, 1e-15);
  EXPECT_NEAR(filter.output().velocity_m_s, state.velocity_m_s, 1e-13);
  EXPECT_NEAR(filter.output().acceleration_m_s2, state.acceleration_m_s2, 1e-10);
  EXPECT_NEAR(filter.output().jerk_m_s3, state.jerk_m_s3, 1e-7);
  // One step later the demand has moved on by what its derivatives say.
  const double dt = 1e-4;
  const Demand& next = filter.step(0.05, dt);
  EXPECT_NEAR(next.position_m,
              state.position_m + state.velocity_m_s * dt + state.acceleration_m_s2 * dt * dt / 2 +
                  state.jerk_m_s3 * dt * dt * dt / 6,
              1e-12);
  EXPECT_NEAR(next.velocity_m_s,
              state.velocity_m_s + state.acceleration_m_s2 * dt + state.jerk_m_s3 * dt * dt / 2,
              1e-7);  // + snap dt^3 / 6
}

TEST(LinearDemandFilter, BadInputHolds) {
  LinearDemandFilter filter(LinearDemandFilter::Params{10.0});
  filter.reset(kStart);
  filter.step(kStart + kStep, 1e-4);
  const Demand before = filter.output();
  EXPECT_EQ(filter.step(kStart + kStep, 0.0).position_m, before.position_m);
  EXPECT_EQ(filter.step(kStart + kStep, NAN).position_m, before.position_m);
  // A NaN demand keeps following the last finite one.
  LinearDemandFilter twin(LinearDemandFilter::Params{10.0});
  twin.reset(kStart);
  twin.step(kStart + kStep, 1e-4);
  for (int i = 0; i < 100; ++i) {
    filter.step(i % 2 ? NAN : kStart + kStep, 1e-4);
    twin.step(kStart + kStep, 1e-4);
  }
  EXPECT_EQ(filter.output().position_m, twin.output().position_m);
  EXPECT_TRUE(std::isfinite(filter.output().jerk_m_s3));
}

TEST(LinearDemandFilter, RejectionNamesFieldValueAndRange) {
  LinearDemandFilter::Params p{-1.0};
  try {
    p.validate();
    FAIL() << "accepted a negative pole frequency";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "pole_frequency_hz = -1 is outside the allowed range [0.01, 5000]"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(LinearDemandFilter(LinearDemandFilter::Params{NAN}), config::ConfigError);
}

TEST(LinearDemandFilter, StepAllocatesNothing) {
  LinearDemandFilter filter(LinearDemandFilter::Params{10.0});
  testing::AllocationCounter counter;
  double sink = 0.0;
  for (int i = 0; i < 10000; ++i) {
    if (i == 5000) filter.reset(Demand{0.05, 0.1, 1.0, 10.0});
    sink += filter.step(0.05 + 0.01 * (i % 7), 1e-4).jerk_m_s3;
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::control
