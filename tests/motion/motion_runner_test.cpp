// The motion runner on its own: MOVE_TO within its limits, STEP, SINE (fade-in, exact start
// time, duration, the approach to the centre), STOP, replacement and abort, the events, no
// allocation.
#include "isa/motion/motion_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "allocation_counter.hpp"
#include "continuity.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::motion {
namespace {

using testing::kPeriodNs;
using testing::kPeriodS;

class MotionRunnerTest : public ::testing::Test {
 protected:
  MotionRunnerTest() : model_(plant::default_plant_params()), runner_(model_, {}) {
    runner_.hold(control::Demand{0.05, 0, 0, 0}, 0.05);
  }
  // One cycle; `measured` defaults to the demand itself (an ideal actuator).
  const control::Demand& cycle() {
    const control::Demand& d =
        runner_.step(now_, kPeriodS, runner_.output(), frame_, runner_.output().position_m);
    continuity_.add(d);
    now_ += kPeriodNs;
    return d;
  }
  std::vector<MotionEvent> events() {
    std::vector<MotionEvent> out;
    MotionEvent e;
    while (runner_.pop_event(e)) out.push_back(e);
    return out;
  }

  control::NominalModel model_;
  MotionRunner runner_;
  plant::SensorFrame frame_ = testing::nominal_frame();
  std::int64_t now_ = 0;
  testing::ContinuityCheck continuity_;
};

MotionSpec move_to(double target, double v, double a, double j) {
  MotionSpec s;
  s.kind = MotionKind::kMoveTo;
  s.target_position_m = target;
  s.max_velocity_m_s = v;
  s.max_acceleration_m_s2 = a;
  s.max_jerk_m_s3 = j;
  return s;
}

MotionSpec sine(double frequency, double duration, std::int64_t start_ns) {
  MotionSpec s;
  s.kind = MotionKind::kSine;
  s.start_time_ns = start_ns;
  s.centre_position_m = 0.05;
  s.amplitude_m = 0.002;
  s.frequency_Hz = frequency;
  s.duration_s = duration;
  return s;
}

TEST_F(MotionRunnerTest, MoveToReachesTheTargetWithinItsOwnLimits) {
  runner_.start(move_to(0.08, 0.1, 4.0, 400.0), 7);
  double peak_v = 0, peak_a = 0, peak_j = 0;
  int cycles = 0;
  while (runner_.phase() != MotionPhase::kCompleted && cycles < 50000) {
    const control::Demand& d = cycle();
    peak_v = std::max(peak_v, std::abs(d.velocity_m_s));
    peak_a = std::max(peak_a, std::abs(d.acceleration_m_s2));
    peak_j = std::max(peak_j, std::abs(d.jerk_m_s3));
    ++cycles;
  }
  ASSERT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_NEAR(runner_.output().position_m, 0.08, 1e-6);
  EXPECT_LE(peak_v, 0.1 * 1.001);
  EXPECT_GT(peak_v, 0.099);
  EXPECT_LE(peak_a, 4.0 * 1.01);
  EXPECT_LE(peak_j, 400.0 * 1.01);
  EXPECT_GT(cycles * kPeriodS, 0.3);  // 30 mm at 0.1 m/s
  EXPECT_LT(continuity_.position_m(), 1e-9);
  const auto e = events();
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].phase, MotionPhase::kWaiting);
  EXPECT_EQ(e[1].phase, MotionPhase::kRunning);
  EXPECT_EQ(e[2].phase, MotionPhase::kCompleted);
  EXPECT_EQ(e[2].tag, 7u);
  // Afterwards it holds the target.
  for (int k = 0; k < 1000; ++k) EXPECT_NEAR(cycle().position_m, 0.08, 1e-6);
}

TEST_F(MotionRunnerTest, MoveToWhereItAlreadyIsCompletesAtOnce) {
  runner_.start(move_to(0.05, 0, 0, 0), 8);
  cycle();
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_EQ(runner_.output().position_m, 0.05);
}

TEST_F(MotionRunnerTest, StartsAtTheFirstCycleAtOrAfterItsStartTime) {
  for (int k = 0; k < 100; ++k) cycle();
  const std::int64_t start = now_ + 5 * kPeriodNs + 37'000;  // between two cycles
  MotionSpec step;
  step.kind = MotionKind::kStep;
  step.target_position_m = 0.06;
  step.start_time_ns = start;
  runner_.start(step, 1);
  while (now_ < start) {
    EXPECT_EQ(runner_.phase(), MotionPhase::kWaiting);
    EXPECT_DOUBLE_EQ(cycle().position_m, 0.05);
  }
  // STEP: the target at once, no derivatives, completed in the same cycle.
  const control::Demand d = cycle();
  EXPECT_EQ(now_ - kPeriodNs - start, 63'000);
  EXPECT_EQ(d.position_m, 0.06);
  EXPECT_EQ(d.velocity_m_s, 0.0);
  EXPECT_EQ(d.acceleration_m_s2, 0.0);
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(cycle().position_m, 0.06);
}

TEST_F(MotionRunnerTest, SineIsExactInTimeFadedInAndOutAndContinuous) {
  for (int k = 0; k < 10; ++k) cycle();
  const std::int64_t start = 2'000'037;  // not on a cycle
  runner_.start(sine(10.0, 1.0, start), 3);
  const double w = 2 * M_PI * 10.0;
  double worst_plain = 0.0;
  while (runner_.phase() != MotionPhase::kCompleted && now_ < 2'000'000'000) {
    const std::int64_t t_ns = now_ - start;
    const control::Demand d = cycle();
    const double t = t_ns * 1e-9;
    if (t < 0) {
      EXPECT_EQ(d.position_m, 0.05);
    } else if (t >= 0.1 && t <= 0.9) {  // full amplitude between the 1-period fades
      worst_plain =
          std::max(worst_plain, std::abs(d.position_m - (0.05 + 0.002 * std::sin(w * t))));
    }
  }
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_NEAR(now_ - kPeriodNs - start, 1'000'000'000, kPeriodNs);
  EXPECT_LT(worst_plain, 1e-15);
  EXPECT_EQ(runner_.output().position_m, 0.05);
  // Velocity continuous through the fade-in and the fade-out (peak 12.6 mm/s; a jump of A w
  // would show here as 0.0126).
  EXPECT_LT(continuity_.position_m(), 1e-10);
  EXPECT_LT(continuity_.velocity_m_s(), 1e-6);
  EXPECT_LT(continuity_.acceleration_m_s2(), 2e-3);
}

TEST_F(MotionRunnerTest, SineWithAStartTimeLongPastStartsNowFadedIn) {
  for (int k = 0; k < 1000; ++k) cycle();
  runner_.start(sine(10.0, 0.5, 1'000'000), 3);  // 99 ms ago
  while (runner_.phase() != MotionPhase::kCompleted && now_ < 2'000'000'000) cycle();
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_LT(continuity_.velocity_m_s(), 1e-6);
}

TEST_F(MotionRunnerTest, SineAwayFromTheCentreFirstMovesThereThroughTheGenerator) {
  runner_.hold(control::Demand{0.02, 0, 0, 0}, 0.02);
  runner_.start(sine(20.0, 0.5, 0), 4);
  double peak_v = 0.0;
  while (runner_.phase() != MotionPhase::kCompleted && now_ < 3'000'000'000) {
    peak_v = std::max(peak_v, std::abs(cycle().velocity_m_s));
  }
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_GT(peak_v, 0.2);  // the approach ran at the generator's speed
  EXPECT_LT(continuity_.position_m(), 1e-9);
  EXPECT_LT(continuity_.velocity_m_s(), 1e-4);
  EXPECT_LT(continuity_.acceleration_m_s2(), 0.5);
}

TEST_F(MotionRunnerTest, StopEndsAnEndlessSineAndBrakesWithoutReversing) {
  runner_.start(sine(5.0, 0.0, 0), 10);
  for (int k = 0; k < 5000; ++k) cycle();  // 0.5 s: full amplitude, at full speed
  const double v0 = runner_.output().velocity_m_s;
  ASSERT_GT(std::abs(v0), 0.01);
  MotionSpec stop;
  stop.kind = MotionKind::kStop;
  stop.max_acceleration_m_s2 = 1.0;
  runner_.start(stop, 11);
  double peak_a = 0.0;
  bool reversed = false;
  int cycles = 0;
  while (runner_.phase() != MotionPhase::kCompleted && cycles < 20000) {
    const control::Demand d = cycle();
    if (cycles > 300) peak_a = std::max(peak_a, std::abs(d.acceleration_m_s2));
    reversed |= d.velocity_m_s * v0 < -1e-6;
    ++cycles;
  }
  EXPECT_EQ(runner_.phase(), MotionPhase::kCompleted);
  EXPECT_FALSE(reversed);
  EXPECT_LE(peak_a, 1.0 * 1.02);  // once the sine's acceleration has been taken off
  EXPECT_TRUE(runner_.at_rest());
  EXPECT_LT(continuity_.velocity_m_s(), 1e-4);
  const auto e = events();
  ASSERT_GE(e.size(), 4u);
  const auto aborted = std::find_if(
      e.begin(), e.end(), [](const MotionEvent& x) { return x.phase == MotionPhase::kAborted; });
  ASSERT_NE(aborted, e.end());
  EXPECT_EQ(aborted->tag, 10u);
  EXPECT_STREQ(aborted->reason, "stopped");
  EXPECT_EQ(e.back().tag, 11u);
  EXPECT_EQ(e.back().phase, MotionPhase::kCompleted);
}

TEST_F(MotionRunnerTest, ANewMotionOrAnAbortEndsTheCurrentOne) {
  runner_.start(move_to(0.09, 0, 0, 0), 1);
  for (int k = 0; k < 300; ++k) cycle();
  runner_.start(move_to(0.01, 0, 0, 0), 2);
  for (int k = 0; k < 300; ++k) cycle();
  runner_.abort("fault");
  for (int k = 0; k < 3000; ++k) cycle();
  EXPECT_EQ(runner_.phase(), MotionPhase::kAborted);
  EXPECT_STREQ(runner_.reason(), "fault");
  EXPECT_TRUE(runner_.at_rest());  // braked to rest
  EXPECT_LT(continuity_.position_m(), 1e-9);
  const auto e = events();
  std::vector<std::pair<std::uint64_t, MotionPhase>> seen;
  for (const auto& x : e) seen.emplace_back(x.tag, x.phase);
  const std::vector<std::pair<std::uint64_t, MotionPhase>> expected = {
      {1, MotionPhase::kWaiting}, {1, MotionPhase::kRunning}, {1, MotionPhase::kAborted},
      {2, MotionPhase::kWaiting}, {2, MotionPhase::kRunning}, {2, MotionPhase::kAborted}};
  EXPECT_EQ(seen, expected);
  EXPECT_STREQ(e[2].reason, "replaced by a new motion");
}

TEST_F(MotionRunnerTest, CyclesAllocateNothing) {
  MotionSpec sweep;
  sweep.kind = MotionKind::kSweep;
  sweep.centre_position_m = 0.05;
  sweep.amplitude_m = 0.001;
  sweep.start_frequency_Hz = 20.0;
  sweep.stop_frequency_Hz = 60.0;
  sweep.frequency_count = 3;
  sweep.settle_cycles = 1;
  sweep.measure_cycles = 1;
  control::testing::AllocationCounter counter;
  runner_.start(move_to(0.06, 0.2, 0, 0), 1);
  for (int k = 0; k < 3000; ++k) cycle();
  runner_.start(sine(30.0, 0.2, 0), 2);
  for (int k = 0; k < 4000; ++k) cycle();
  runner_.start(sweep, 3);
  for (int k = 0; k < 8000; ++k) cycle();
  runner_.stop(runner_.output(), 2.0);
  for (int k = 0; k < 100; ++k) cycle();
  MotionEvent e;
  while (runner_.pop_event(e)) {
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace isa::motion
