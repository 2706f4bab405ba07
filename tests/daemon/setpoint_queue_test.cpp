// The daemon's two halves, DDS-free, in simulated time, around the one ordered inbox
// (issue 12 item 3; issue 10 items 3 and 4):
//  - a burst of timed setpoints reaches the RT side whole and in order; what the
//    interpolator cannot hold (16 points ahead) is refused there and counted in
//    Status.rt_refused_setpoints, never silently replaced;
//  - a flood the RT side cannot keep up with is dropped only beyond the inbox's room for
//    setpoints, each one counted in Status.dropped_setpoints, and a QUICK_STOP sent in the
//    middle of it still reaches the RT side and is applied at the next cycle;
//  - setpoints are refused by the DDS side while a motion runs, with the reason.
#include <gtest/gtest.h>

#include <string>

#include "actuator.hpp"
#include "actuator_supervisor.hpp"
#include "isa/rt/clock.hpp"
#include "isa/service/service_config.hpp"
#include "sample_config.hpp"

namespace isa::daemon {
namespace {

constexpr std::uint64_t kClient = 42;

class SetpointQueue : public ::testing::Test {
 protected:
  SetpointQueue()
      : config_(service::parse_service_config(testing::sample_config_text(), "test", ".")),
        actuator_(config_.actuators.at(0), config_.rt),
        supervisor_(actuator_) {}

  void step(int cycles) {
    for (int i = 0; i < cycles; ++i) {
      rt::CycleInfo info;
      info.cycle = ++cycle_;
      info.scheduled_ns = (sim_ns_ += 100'000);
      TelemetrySample sample;
      actuator_.step(info, 0, &sample);
      last_ = sample;
    }
  }
  void activate() {
    supervisor_.backend_started(actuator_.start_backend());
    isa_v2_OwnershipRequest claim{};
    claim.actuator_id = 1;
    claim.client_id = kClient;
    claim.action = isa_v2_OWNERSHIP_CLAIM;
    supervisor_.on_ownership(claim, 7);
    for (auto kind : {isa_v2_STATE_COMMAND_ENABLE, isa_v2_STATE_COMMAND_ACTIVATE}) {
      isa_v2_StateCommand c{};
      c.actuator_id = 1;
      c.client_id = kClient;
      c.request_id = ++request_;
      c.command = kind;
      ASSERT_EQ(supervisor_.on_state_command(c).code, isa_v2_RESULT_ACCEPTED);
      step(10);
    }
  }
  std::optional<std::string> setpoint(double position_m, std::int64_t time_ns) {
    isa_v2_Setpoint sp{};
    sp.actuator_id = 1;
    sp.client_id = kClient;
    sp.sequence_number = ++sequence_;
    sp.time_ns = time_ns;
    sp.position_m = position_m;
    return supervisor_.on_setpoint(sp);
  }
  isa_v2_Status status() {
    supervisor_.poll();
    isa_v2_Status s{};
    supervisor_.fill_status(s);
    return s;
  }

  service::ServiceConfig config_;
  Actuator actuator_;
  ActuatorSupervisor supervisor_;
  TelemetrySample last_;
  std::uint64_t cycle_ = 0, request_ = 0, sequence_ = 0;
  // The RT side's clock: simulated, from the service clock's now (the DDS side stamps
  // arrivals with that clock).
  std::int64_t sim_ns_ = rt::monotonic_now_ns();
};

// 20 timed points written before the RT side runs: all reach it in order; the interpolator
// holds its anchor and 15 points ahead, so the demand reaches the 15th's position exactly at
// its time, and the last 5 are refused there and counted.
TEST_F(SetpointQueue, ABurstBeyondTheInterpolatorIsCarriedInOrderAndTheRestCounted) {
  activate();
  const double start_m = last_.loop.demand.position_m;
  // Ahead of the DDS side's clock (it stamps the arrivals) by far more than a loaded machine
  // can lag between these calls: each point is still ahead when it arrives.
  const std::int64_t t0 = rt::monotonic_now_ns() + 100'000'000;
  for (int k = 0; k < 20; ++k) {
    EXPECT_FALSE(setpoint(start_m + 1e-4 * (k + 1), t0 + k * 1'000'000)) << k;
  }
  isa_v2_Status s = status();
  EXPECT_EQ(s.dropped_setpoints, 0u);
  EXPECT_EQ(s.rejected_setpoints, 0u);
  double max_demand_m = 0.0;
  while (sim_ns_ < t0 + 20'000'000) {
    step(1);
    max_demand_m = std::max(max_demand_m, last_.loop.demand.position_m);
  }
  EXPECT_NEAR(max_demand_m, start_m + 15e-4, 1e-9);  // the 15th, never the refused ones
  s = status();
  EXPECT_EQ(s.rt_refused_setpoints, 5u);
  EXPECT_EQ(s.dropped_setpoints, 0u);
}

// 5000 setpoints (a flood at many times the loop's rate) with a QUICK_STOP after the first
// 2500, all before the RT side runs: the inbox takes setpoints up to its room (256 - 32),
// the stop goes in regardless, and the next cycle runs STOPPING.
TEST_F(SetpointQueue, AQuickStopInAFloodReachesTheRtSideAndIsAppliedAtOnce) {
  activate();
  const double start_m = last_.loop.demand.position_m;
  for (int k = 0; k < 2500; ++k) EXPECT_FALSE(setpoint(start_m + 1e-3, 0)) << k;
  isa_v2_StateCommand stop{};
  stop.actuator_id = 1;
  stop.client_id = kClient;
  stop.request_id = ++request_;
  stop.command = isa_v2_STATE_COMMAND_QUICK_STOP;
  ASSERT_EQ(supervisor_.on_state_command(stop).code, isa_v2_RESULT_ACCEPTED);
  int refused_after_stop = 0;
  for (int k = 0; k < 2500; ++k) refused_after_stop += setpoint(start_m + 2e-3, 0) ? 1 : 0;
  EXPECT_EQ(refused_after_stop, 2500);  // the DDS side refuses them: STOPPING
  step(1);
  EXPECT_EQ(last_.loop.state, service::State::kStopping);
  const isa_v2_Status s = status();
  const std::size_t room = loop::kInboxCapacity - loop::CommandSender::kSetpointHeadroom;
  EXPECT_EQ(s.dropped_setpoints, 2500u - room);
  // Those that got in were taken before the stop, in order; stamped "now" in one burst they
  // all lie ahead, so the interpolator kept what it holds and the rest were counted.
  EXPECT_GT(s.rt_refused_setpoints, 0u);
  EXPECT_LT(s.rt_refused_setpoints, room);
}

TEST_F(SetpointQueue, SetpointsWhileAMotionRunsAreRefusedOnTheDdsSideWithTheReason) {
  activate();
  isa_v2_MotionCommand move{};
  move.actuator_id = 1;
  move.client_id = kClient;
  move.request_id = ++request_;
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = last_.loop.demand.position_m + 0.01;
  ASSERT_EQ(supervisor_.on_motion(move).message.code, isa_v2_RESULT_ACCEPTED);
  step(10);
  const std::optional<std::string> refused = setpoint(0.05, 0);
  ASSERT_TRUE(refused);
  EXPECT_EQ(*refused, "a motion command (request " + std::to_string(request_) + " of client " +
                          std::to_string(kClient) + ") runs: setpoints are refused until it ends");
  const isa_v2_Status s = status();
  EXPECT_EQ(s.rejected_setpoints, 1u);
  EXPECT_STREQ(s.last_setpoint_rejection, refused->c_str());
  EXPECT_EQ(s.rt_refused_setpoints, 0u);
}

// What reaches the RT side in a state that no longer takes setpoints (here pushed straight
// into the inbox in HOLD) is refused there and counted.
TEST_F(SetpointQueue, WhatTheRtSideRefusesIsCounted) {
  supervisor_.backend_started(actuator_.start_backend());
  step(10);
  loop::SetpointCommand late;
  late.setpoint.position_m = 0.05;
  ASSERT_TRUE(actuator_.inbox().try_push(late));
  ASSERT_TRUE(actuator_.inbox().try_push(late));
  step(10);
  EXPECT_EQ(status().rt_refused_setpoints, 2u);
}

// A backend that does not start (its lifecycle's error) takes the actuator from INIT to FAULT
// with a backend_link fault naming the error, instead of to DISABLED.
TEST_F(SetpointQueue, ABackendThatDoesNotStartIsABackendLinkFault) {
  supervisor_.backend_started("no reply from 10.0.0.7:5000");
  EXPECT_EQ(supervisor_.state(), service::State::kFault);
  const isa_v2_Status s = status();
  EXPECT_EQ(s.state, isa_v2_STATE_FAULT);
  EXPECT_EQ(s.latched_faults & isa_v2_FAULT_BACKEND_LINK, isa_v2_FAULT_BACKEND_LINK);
  EXPECT_NE(
      std::string(s.transition_reason).find("backend did not start: no reply from 10.0.0.7:5000"),
      std::string::npos)
      << s.transition_reason;
}

}  // namespace
}  // namespace isa::daemon
