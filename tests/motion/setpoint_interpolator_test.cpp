// Setpoint interpolation: exact on a ramp (one interval behind for "now" stamps, no lag for
// stamped ones), the feed-forward, holding and the stale flag on a late stream, continuity
// under arrival jitter, no allocation.
#include "isa/motion/setpoint_interpolator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "continuity.hpp"

namespace isa::motion {
namespace {

using testing::kPeriodNs;

constexpr std::int64_t kStreamNs = 1'000'000;  // a 1 kHz stream

double ramp(std::int64_t t_ns) {
  return 0.01 + 0.05 * static_cast<double>(t_ns) * 1e-9;
}

SetpointInterpolator::Params params() {
  return {};
}

TEST(SetpointInterpolator, NowStampedRampIsExactOneIntervalBehind) {
  SetpointInterpolator interp(params());
  interp.restart(0, control::Demand{ramp(-kStreamNs), 0, 0, 0});
  double worst = 0.0, worst_velocity = 0.0;
  for (std::int64_t now = 0; now <= 200'000'000; now += kPeriodNs) {
    if (now % kStreamNs == 0) interp.push(TimedSetpoint{0, ramp(now)}, now);
    const auto s = interp.sample(now);
    worst = std::max(worst, std::abs(s.demand.position_m - ramp(now - kStreamNs)));
    worst_velocity = std::max(worst_velocity, std::abs(s.demand.velocity_m_s - 0.05));
    EXPECT_FALSE(s.stale);
  }
  EXPECT_EQ(interp.interval_ns(), kStreamNs);
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_velocity, 1e-9);
}

TEST(SetpointInterpolator, StampedAheadRampIsExactWithoutLag) {
  SetpointInterpolator interp(params());
  interp.restart(0, control::Demand{ramp(0), 0, 0, 0});
  double worst = 0.0;
  for (std::int64_t now = 0; now <= 100'000'000; now += kPeriodNs) {
    // Each setpoint says where to be one stream interval from now.
    if (now % kStreamNs == 0)
      interp.push(TimedSetpoint{now + kStreamNs, ramp(now + kStreamNs)}, now);
    worst = std::max(worst, std::abs(interp.sample(now).demand.position_m - ramp(now)));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SetpointInterpolator, FeedForwardIsInterpolatedAndUsed) {
  // A 5 Hz sine streamed at 1 kHz with its velocity and acceleration as feed-forward.
  const double w = 2 * M_PI * 5;
  const auto x = [&](std::int64_t t) { return 0.05 + 0.01 * std::sin(w * t * 1e-9); };
  const auto v = [&](std::int64_t t) { return 0.01 * w * std::cos(w * t * 1e-9); };
  const auto a = [&](std::int64_t t) { return -0.01 * w * w * std::sin(w * t * 1e-9); };
  SetpointInterpolator interp(params());
  interp.restart(0, control::Demand{x(0), v(0), a(0), 0});
  double worst_v = 0.0, worst_a = 0.0;
  for (std::int64_t now = 0; now <= 400'000'000; now += kPeriodNs) {
    if (now % kStreamNs == 0) {
      interp.push(TimedSetpoint{now + kStreamNs, x(now + kStreamNs), true, v(now + kStreamNs),
                                a(now + kStreamNs)},
                  now);
    }
    const auto s = interp.sample(now);
    worst_v = std::max(worst_v, std::abs(s.demand.velocity_m_s - v(now)));
    worst_a = std::max(worst_a, std::abs(s.demand.acceleration_m_s2 - a(now)));
  }
  // Linear interpolation of the feed-forward over 1 ms: errors of order w^2 A h^2 / 8.
  EXPECT_LT(worst_v, 1e-4);
  EXPECT_LT(worst_a, 0.02);
  EXPECT_GT(worst_a, 0.0);  // it is the interpolated feed-forward, not the slope
}

TEST(SetpointInterpolator, LateStreamHoldsAndTurnsStaleAfterTwoIntervals) {
  SetpointInterpolator interp(params());
  interp.restart(0, control::Demand{ramp(-kStreamNs), 0, 0, 0});
  std::int64_t now = 0;
  for (; now <= 10 * kStreamNs; now += kPeriodNs) {
    if (now % kStreamNs == 0) interp.push(TimedSetpoint{0, ramp(now)}, now);
    interp.sample(now);
  }
  const std::int64_t last_arrival = 10 * kStreamNs;
  for (; now <= last_arrival + 5 * kStreamNs; now += kPeriodNs) {
    const auto s = interp.sample(now);
    // The last point (reached one interval after it arrived) is held, not extrapolated.
    if (now >= last_arrival + kStreamNs) {
      EXPECT_DOUBLE_EQ(s.demand.position_m, ramp(last_arrival));
      EXPECT_EQ(s.demand.velocity_m_s, 0.0);
    }
    EXPECT_EQ(s.stale, now - last_arrival > 2 * kStreamNs) << now - last_arrival;
  }
  // The stream resumes: it continues from the held demand without a jump.
  const double held = interp.sample(now).demand.position_m;
  interp.push(TimedSetpoint{0, held + 0.001}, now);
  const auto s = interp.sample(now);
  EXPECT_DOUBLE_EQ(s.demand.position_m, held);
  EXPECT_FALSE(s.stale);
}

TEST(SetpointInterpolator, ArrivalJitterKeepsTheDemandContinuous) {
  // Arrivals jitter by up to +/-0.4 ms around 1 kHz: every new point lies ahead of the
  // demand, so the position never jumps; it moves at most the ramp's slope-ish per period.
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> jitter(-4, 4);
  SetpointInterpolator interp(params());
  interp.restart(0, control::Demand{ramp(0), 0, 0, 0});
  std::int64_t next_arrival = kStreamNs;
  double previous = ramp(0), largest_move = 0.0, worst_lag = 0.0;
  for (std::int64_t now = 0; now <= 500'000'000; now += kPeriodNs) {
    if (now >= next_arrival) {
      interp.push(TimedSetpoint{0, ramp(now)}, now);
      next_arrival = now + kStreamNs + jitter(rng) * kPeriodNs;
    }
    const double x = interp.sample(now).demand.position_m;
    largest_move = std::max(largest_move, std::abs(x - previous));
    worst_lag = std::max(worst_lag, std::abs(x - ramp(now - kStreamNs)));
    previous = x;
  }
  // 0.05 m/s: 5 um per period; jitter steepens segments by at most 1 / 0.6.
  EXPECT_LT(largest_move, 5e-6 / 0.6 + 1e-9);
  EXPECT_LT(worst_lag, 0.05 * 1e-3);  // within one interval's travel of the nominal lag
}

TEST(SetpointInterpolator, PastStampAppliesAtOnceAndNewerStampsSupersede) {
  SetpointInterpolator interp(params());
  interp.restart(1'000'000, control::Demand{0.03, 0, 0, 0});
  interp.push(TimedSetpoint{500'000, 0.04}, 1'000'000);  // already due: at once
  EXPECT_DOUBLE_EQ(interp.sample(1'000'000).demand.position_m, 0.04);
  // Two points ahead, then a correction stamped before the second: the second is dropped.
  interp.push(TimedSetpoint{3'000'000, 0.06}, 1'000'000);
  interp.push(TimedSetpoint{5'000'000, 0.08}, 1'100'000);
  interp.push(TimedSetpoint{4'000'000, 0.05}, 1'200'000);
  EXPECT_NEAR(interp.sample(2'000'000).demand.position_m, 0.05, 1e-12);
  EXPECT_NEAR(interp.sample(3'500'000).demand.position_m, 0.055, 1e-12);
  EXPECT_NEAR(interp.sample(6'000'000).demand.position_m, 0.05, 1e-12);
}

TEST(SetpointInterpolator, PushAndSampleAllocateNothing) {
  SetpointInterpolator interp(params());
  control::testing::AllocationCounter counter;
  double sink = 0.0;
  for (std::int64_t now = 0; now <= 50'000'000; now += kPeriodNs) {
    if (now % 700'000 == 0)
      interp.push(TimedSetpoint{now % 3 ? 0 : now + 4'000'000, ramp(now)}, now);
    sink += interp.sample(now).demand.position_m;
  }
  interp.anchor(60'000'000, control::Demand{0.02, 0, 0, 0});
  interp.restart(60'000'000, control::Demand{0.02, 0, 0, 0});
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace isa::motion
