// One sensor channel's checks: non-finite at once, implausible and stuck after their times
// (within one cycle, not before), clearing when the cause goes; saturation is not a fault.
#include "isa/supervision/channel_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace isa::supervision {
namespace {

constexpr double kDt = 100e-6;
constexpr double kExcitation_m = 30e-6;

ChannelSettings settings(StuckRule rule) {
  return {0.0, 200e5, 0.01, 0.05, kExcitation_m, rule};
}

// Cycles (1-based) until `check` reports `expected`, at most `limit`; 0 if it never does.
template <class Reading, class Command>
int cycles_until(ChannelCheck& check, ChannelProblem expected, int limit, Reading reading,
                 Command command, bool saturated = false, bool supply_up = true) {
  for (int i = 1; i <= limit; ++i) {
    if (check.step(reading(i), saturated, command(i), supply_up, kDt) == expected) return i;
  }
  return 0;
}

const auto kAlternating = [](int i) { return i % 2 == 0 ? 60e-6 : -60e-6; };
const auto kStill = [](int) { return 0.0; };
const auto kConstant = [](int) { return 100e5; };

TEST(ChannelCheck, NonFiniteAtOnceAndClearsWithTheNextFiniteReading) {
  ChannelCheck check(settings(StuckRule::kValveMoved));
  EXPECT_EQ(check.step(NAN, false, 0.0, true, kDt), ChannelProblem::kNonFinite);
  EXPECT_EQ(check.step(INFINITY, false, 0.0, true, kDt), ChannelProblem::kNonFinite);
  EXPECT_EQ(check.step(100e5, false, 0.0, true, kDt), ChannelProblem::kNone);
}

TEST(ChannelCheck, ImplausibleAfterItsTimeAndNotBefore) {
  ChannelCheck check(settings(StuckRule::kNever));
  // 0.01 s at 100 us: the 100th cycle outside the range, not the 99th.
  EXPECT_EQ(cycles_until(
                check, ChannelProblem::kImplausible, 1000, [](int i) { return 201e5 + i; }, kStill),
            100);
  EXPECT_EQ(check.step(150e5, false, 0.0, true, kDt), ChannelProblem::kNone);
  // One sample back inside restarts the time.
  for (int i = 0; i < 99; ++i)
    ASSERT_EQ(check.step(-1e5, false, 0.0, true, kDt), ChannelProblem::kNone);
  EXPECT_EQ(check.step(1e5, false, 0.0, true, kDt), ChannelProblem::kNone);
  EXPECT_EQ(check.step(-1e5, false, 0.0, true, kDt), ChannelProblem::kNone);
}

TEST(ChannelCheck, ImplausibleWithZeroTimeTripsAtOnce) {
  ChannelSettings s = settings(StuckRule::kNever);
  s.implausible_time_s = 0.0;
  ChannelCheck check(s);
  EXPECT_EQ(check.step(-1.0, false, 0.0, true, kDt), ChannelProblem::kImplausible);
}

TEST(ChannelCheck, SaturatedReadingIsNeitherImplausibleNorStuck) {
  ChannelCheck check(settings(StuckRule::kValveMoved));
  // At its full-scale end for 10 s while the valve moves: flagged saturated, so no fault.
  EXPECT_EQ(
      cycles_until(
          check, ChannelProblem::kStuck, 100000, [](int) { return 200e5; }, kAlternating, true),
      0);
  EXPECT_EQ(
      cycles_until(
          check, ChannelProblem::kImplausible, 1000, [](int) { return 250e5; }, kAlternating, true),
      0);
}

TEST(ChannelCheck, StuckWhileTheValveMovesAfterItsTime) {
  ChannelCheck check(settings(StuckRule::kValveMoved));
  // The first reading starts the unchanged time; 0.05 s later (500 cycles) it is stuck.
  EXPECT_EQ(cycles_until(check, ChannelProblem::kStuck, 1000, kConstant, kAlternating), 501);
  EXPECT_NEAR(check.unchanged_s(), 0.05, 1e-9);
  EXPECT_NEAR(check.command_span_m(), 120e-6, 1e-12);
  // A changed reading clears it.
  EXPECT_EQ(check.step(100e5 + 5e3, false, 60e-6, true, kDt), ChannelProblem::kNone);
}

TEST(ChannelCheck, ConstantReadingWithAStillValveIsNotStuck) {
  // A noise-free sensor on a steady quantity: constant for 10 s, valve still (or moving less
  // than the excitation): no fault.
  ChannelCheck check(settings(StuckRule::kValveMoved));
  EXPECT_EQ(cycles_until(check, ChannelProblem::kStuck, 100000, kConstant, kStill), 0);
  EXPECT_EQ(cycles_until(check, ChannelProblem::kStuck, 100000, kConstant,
                         [](int i) { return i % 2 == 0 ? 14e-6 : -14e-6; }),
            0);
}

TEST(ChannelCheck, NotStuckWhileTheSupplyIsDown) {
  ChannelCheck check(settings(StuckRule::kValveMoved));
  EXPECT_EQ(
      cycles_until(check, ChannelProblem::kStuck, 10000, kConstant, kAlternating, false, false), 0);
}

TEST(ChannelCheck, StuckTimeZeroDisablesTheCheck) {
  ChannelSettings s = settings(StuckRule::kValveMoved);
  s.stuck_time_s = 0.0;
  ChannelCheck check(s);
  EXPECT_EQ(cycles_until(check, ChannelProblem::kStuck, 10000, kConstant, kAlternating), 0);
}

TEST(ChannelCheck, PositionStuckNeedsTheValveHeldOpenOnOneSide) {
  ChannelSettings s{0.0, 0.1, 0.01, 0.05, kExcitation_m, StuckRule::kValveHeldOpen};
  const auto position = [](int) { return 0.05; };
  ChannelCheck moving(s);
  // A valve swinging through null (a loop holding against a changing load): not stuck.
  EXPECT_EQ(cycles_until(moving, ChannelProblem::kStuck, 10000, position, kAlternating), 0);
  ChannelCheck open(s);
  EXPECT_EQ(cycles_until(open, ChannelProblem::kStuck, 1000, position, [](int) { return -40e-6; }),
            501);
}

}  // namespace
}  // namespace isa::supervision
