// The demand pipeline through the states and sources: HOLD latching, setpoints through the
// shaper and raw, motions taking over and handing back, STOPPING, the soft limits; no jump at
// any hand-over; no allocation.
#include "isa/motion/demand_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "allocation_counter.hpp"
#include "continuity.hpp"
#include "isa/plant/parameters.hpp"

namespace isa::motion {
namespace {

using testing::kPeriodNs;
using testing::kPeriodS;

class DemandPipelineTest : public ::testing::Test {
 protected:
  DemandPipelineTest() : model_(plant::default_plant_params()), pipeline_(model_, {}) {}

  const DemandPipeline::Output& cycle(double measured_m = 0.0) {
    const DemandPipeline::Output& out = pipeline_.step(now_, kPeriodS, frame_, measured_m);
    if (pipeline_.mode() != PipelineMode::kOpenLoop) continuity_.add(out.demand);
    now_ += kPeriodNs;
    return out;
  }
  // A 1 kHz stream stamped "now" for `cycles` loop cycles.
  void stream(double from_m, double rate_m_s, int cycles, bool use_generator) {
    for (int k = 0; k < cycles; ++k) {
      if (k % 10 == 0) {
        pipeline_.push_setpoint(
            TimedSetpoint{0, from_m + rate_m_s * k * kPeriodS, false, 0, 0, use_generator}, now_);
      }
      cycle();
    }
  }
  void activate_at(double position_m) {
    pipeline_.enter(PipelineMode::kHold, position_m, 0.0);
    cycle(position_m);
    pipeline_.enter(PipelineMode::kActive, position_m, 0.0);
  }

  control::NominalModel model_;
  DemandPipeline pipeline_;
  plant::SensorFrame frame_ = testing::nominal_frame();
  std::int64_t now_ = 1'000'000'000;
  testing::ContinuityCheck continuity_;
};

TEST_F(DemandPipelineTest, OpenLoopFollowsThePistonAndHoldLatchesIt) {
  for (int k = 0; k < 10; ++k) EXPECT_EQ(cycle(0.03 + k * 1e-4).demand.position_m, 0.03 + k * 1e-4);
  pipeline_.enter(PipelineMode::kHold, 0.0312, 0.0);
  for (int k = 0; k < 1000; ++k) {
    const auto& out = cycle(0.02);  // the measurement no longer matters
    EXPECT_EQ(out.demand.position_m, 0.0312);
    EXPECT_EQ(out.demand.velocity_m_s, 0.0);
  }
  // Outside the soft limits: the latch is brought inside them, through the generator.
  pipeline_.enter(PipelineMode::kOpenLoop, 0.0, 0.0);
  cycle(0.001);
  pipeline_.enter(PipelineMode::kHold, 0.001, 0.0);
  double last = 0.0;
  for (int k = 0; k < 2000; ++k) last = cycle().demand.position_m;
  EXPECT_NEAR(last, 0.005, 1e-6);
}

TEST_F(DemandPipelineTest, SetpointsMotionAndBackWithoutAJump) {
  activate_at(0.04);
  // Setpoints through the constrained trajectory (the configured source).
  stream(0.04, 0.05, 3000, true);
  EXPECT_TRUE(pipeline_.output().following_setpoints);
  EXPECT_GT(pipeline_.output().demand.velocity_m_s, 0.04);
  // A MOVE_TO takes over mid-stream, from the moving demand.
  MotionSpec move;
  move.kind = MotionKind::kMoveTo;
  move.target_position_m = 0.07;
  ASSERT_TRUE(pipeline_.start_motion(move, 5));
  cycle();
  EXPECT_FALSE(pipeline_.output().following_setpoints);
  // Setpoints are ignored while it runs.
  EXPECT_FALSE(pipeline_.push_setpoint(TimedSetpoint{0, 0.02}, now_));
  int cycles = 0;
  while (pipeline_.motion().phase() != MotionPhase::kCompleted && ++cycles < 20000) cycle();
  EXPECT_EQ(pipeline_.motion().phase(), MotionPhase::kCompleted);
  EXPECT_NEAR(pipeline_.output().demand.position_m, 0.07, 1e-6);
  // The next setpoints take over from there (raw now).
  stream(0.07, -0.02, 2000, false);
  EXPECT_NEAR(pipeline_.output().demand.position_m, 0.07 - 0.02 * 0.1989, 1e-6);  // 1 ms behind
  // Raw -> shaped -> raw within the stream.
  stream(pipeline_.output().demand.position_m, -0.02, 1000, true);
  stream(pipeline_.output().demand.position_m, -0.02, 1000, false);
  // No position jump anywhere (the raw stream's velocity steps, its position does not).
  EXPECT_LT(continuity_.jump_m(), 1e-9);
}

TEST_F(DemandPipelineTest, ShapedHandOversKeepVelocityAndAccelerationContinuous) {
  activate_at(0.03);
  stream(0.03, 0.1, 2000, true);
  MotionSpec move;
  move.kind = MotionKind::kMoveTo;
  move.target_position_m = 0.08;
  move.max_velocity_m_s = 0.15;
  pipeline_.start_motion(move, 1);
  for (int k = 0; k < 500; ++k) cycle();
  // Mid-move: STOPPING at 3 m/s^2 (3.8 mm from 0.15 m/s).
  ASSERT_GT(pipeline_.output().demand.velocity_m_s, 0.14);
  pipeline_.enter(PipelineMode::kStopping, 0.0, 3.0);
  MotionEvent e;
  bool aborted = false;
  while (pipeline_.pop_motion_event(e)) {
    aborted |= e.phase == MotionPhase::kAborted && std::string(e.reason) == "stopping";
  }
  EXPECT_TRUE(aborted);
  double peak_a = 0.0;
  int cycles = 0;
  while (!cycle().at_rest && ++cycles < 50000) {
    if (cycles > 2000)
      peak_a = std::max(peak_a, std::abs(pipeline_.output().demand.acceleration_m_s2));
    EXPECT_GE(pipeline_.output().demand.velocity_m_s, -1e-6);  // brakes, never reverses
  }
  EXPECT_LT(cycles, 50000);
  EXPECT_LE(peak_a, 3.0 * 1.02);
  const double rest = pipeline_.output().demand.position_m;
  pipeline_.enter(PipelineMode::kHold, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) EXPECT_NEAR(cycle().demand.position_m, rest, 1e-9);
  // Shaped source, generator, stop, hold: continuous in velocity and acceleration too.
  EXPECT_LT(continuity_.position_m(), 1e-9);
  EXPECT_LT(continuity_.velocity_m_s(), 1e-4);
  EXPECT_LT(continuity_.acceleration_m_s2(), 0.5);
}

TEST_F(DemandPipelineTest, AStopThatWouldPassASoftLimitBrakesHarder) {
  // At 0.45 m/s, 2 m/s^2 would need 51 mm; the upper soft limit is 30 mm away: the stop
  // brakes just hard enough and comes to rest at it, never clamped.
  activate_at(0.03);
  MotionSpec move;
  move.kind = MotionKind::kMoveTo;
  move.target_position_m = 0.095;
  pipeline_.start_motion(move, 1);
  while (pipeline_.output().demand.position_m < 0.065) cycle();
  ASSERT_GT(pipeline_.output().demand.velocity_m_s, 0.449);
  pipeline_.enter(PipelineMode::kStopping, 0.0, 2.0);
  bool clamped = false;
  int cycles = 0;
  while (!cycle().at_rest && ++cycles < 50000) {
    clamped |= pipeline_.output().soft_limited;
    EXPECT_GE(pipeline_.output().demand.velocity_m_s, -1e-6);
  }
  EXPECT_LT(cycles, 50000);
  EXPECT_FALSE(clamped);
  EXPECT_LE(pipeline_.output().demand.position_m, 0.095);
  EXPECT_GT(pipeline_.output().demand.position_m, 0.094);
  EXPECT_LT(continuity_.velocity_m_s(), 1e-4);
}

TEST_F(DemandPipelineTest, SoftLimitsClampAndFlag) {
  activate_at(0.09);
  bool flagged = false;
  for (int k = 0; k < 2000; ++k) {
    if (k % 10 == 0) pipeline_.push_setpoint(TimedSetpoint{0, 0.099}, now_);
    const auto& out = cycle();
    EXPECT_LE(out.demand.position_m, 0.095);
    flagged |= out.soft_limited;
  }
  EXPECT_TRUE(flagged);
  EXPECT_EQ(pipeline_.output().demand.position_m, 0.095);
}

TEST_F(DemandPipelineTest, StaleStreamIsFlaggedAndHeld) {
  activate_at(0.05);
  stream(0.05, 0.01, 500, false);
  EXPECT_FALSE(pipeline_.output().setpoint_stale);
  const double held = pipeline_.output().demand.position_m;
  for (int k = 0; k < 100; ++k) cycle();
  EXPECT_TRUE(pipeline_.output().setpoint_stale);
  EXPECT_NEAR(pipeline_.output().demand.position_m, held + 0.01 * kPeriodS, 1e-9);
}

TEST_F(DemandPipelineTest, NothingIsTakenOutsideActive) {
  pipeline_.enter(PipelineMode::kHold, 0.05, 0.0);
  MotionSpec move;
  move.kind = MotionKind::kMoveTo;
  move.target_position_m = 0.06;
  EXPECT_FALSE(pipeline_.start_motion(move, 1));
  EXPECT_FALSE(pipeline_.push_setpoint(TimedSetpoint{0, 0.06}, now_));
  for (int k = 0; k < 100; ++k) EXPECT_EQ(cycle().demand.position_m, 0.05);
}

TEST_F(DemandPipelineTest, EveryCycleCallAllocatesNothing) {
  control::testing::AllocationCounter counter;
  activate_at(0.04);
  stream(0.04, 0.05, 1000, true);
  pipeline_.select(control::DemandSource::kLinearFilter);
  stream(0.045, 0.05, 1000, true);
  stream(0.05, 0.05, 1000, false);
  MotionSpec sine;
  sine.kind = MotionKind::kSine;
  sine.centre_position_m = 0.05;
  sine.amplitude_m = 0.001;
  sine.frequency_Hz = 20.0;
  pipeline_.start_motion(sine, 2);
  for (int k = 0; k < 3000; ++k) cycle();
  pipeline_.abort_motion("test");
  pipeline_.enter(PipelineMode::kStopping, 0.0, 2.0);
  for (int k = 0; k < 1000; ++k) cycle();
  pipeline_.enter(PipelineMode::kHold, 0.0, 0.0);
  pipeline_.enter(PipelineMode::kOpenLoop, 0.0, 0.0);
  for (int k = 0; k < 10; ++k) cycle(0.03);
  MotionEvent e;
  while (pipeline_.pop_motion_event(e)) {
  }
  EXPECT_EQ(counter.allocations(), 0);
}

}  // namespace
}  // namespace isa::motion
