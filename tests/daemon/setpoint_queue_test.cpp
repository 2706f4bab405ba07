// Issue 10 items 2, 3 and 4 on the daemon's two halves, DDS-free, in simulated time:
//  - a burst of setpoints is carried to the RT side in order up to the queue's 16; each one
//    beyond is counted in Status.dropped_setpoints (item 4);
//  - setpoints are refused by the DDS side while a motion runs, with the reason (item 3);
//    what the RT side refuses (a setpoint of an epoch it has left) is counted in
//    Status.rt_refused_setpoints;
//  - a loop stall beyond rt.max_stall_s is an rt_overrun on a hardware backend, with the
//    reason, and nothing on the simulated plant (item 2).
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
    supervisor_.handle(service::Event::kInitComplete);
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

// 20 timed points written before the RT side runs: the first 16 go through in order (the
// demand reaches the 16th's position exactly at its time), the last 4 are counted.
TEST_F(SetpointQueue, ABurstBeyondTheQueueIsCarriedInOrderUpToSixteenAndTheRestCounted) {
  activate();
  const double start_m = last_.demand.position_m;
  const std::int64_t t0 = sim_ns_ + 5'000'000;
  for (int k = 0; k < 20; ++k) {
    EXPECT_FALSE(setpoint(start_m + 1e-4 * (k + 1), t0 + k * 1'000'000)) << k;
  }
  isa_v2_Status s = status();
  EXPECT_EQ(s.dropped_setpoints, 4u);
  EXPECT_EQ(s.rejected_setpoints, 0u);
  double max_demand_m = 0.0;
  while (sim_ns_ < t0 + 20'000'000) {
    step(1);
    max_demand_m = std::max(max_demand_m, last_.demand.position_m);
  }
  EXPECT_NEAR(max_demand_m, start_m + 16e-4, 1e-9);  // the 16th, never the dropped ones
  s = status();
  EXPECT_EQ(s.rt_refused_setpoints, 0u);
  EXPECT_EQ(s.dropped_setpoints, 4u);
}

TEST_F(SetpointQueue, SetpointsWhileAMotionRunsAreRefusedOnTheDdsSideWithTheReason) {
  activate();
  isa_v2_MotionCommand move{};
  move.actuator_id = 1;
  move.client_id = kClient;
  move.request_id = ++request_;
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = last_.demand.position_m + 0.01;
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

TEST_F(SetpointQueue, WhatTheRtSideRefusesIsCounted) {
  activate();
  SetpointCommand stale;
  stale.setpoint.position_m = 0.05;
  stale.epoch = 1;  // DISABLED's epoch, long left
  ASSERT_TRUE(actuator_.setpoint_in.try_push(stale));
  ASSERT_TRUE(actuator_.setpoint_in.try_push(stale));
  step(10);
  EXPECT_EQ(status().rt_refused_setpoints, 2u);
}

class StallFault : public ::testing::TestWithParam<const char*> {};

// A 30 ms stall: rt_overrun with its reason on hardware (rt.max_stall_s 10 ms), nothing on
// the simulated plant; 9 ms is below the limit on either.
TEST_P(StallFault, AStallBeyondMaxStallIsAnOverrunOnlyOnHardware) {
  const std::string backend = GetParam();
  service::ServiceConfig config =
      service::parse_service_config(testing::sample_config_text(), "test", ".");
  // The configuration refuses `backend: hardware` until a link exists; the stall policy only
  // reads the kind, so the test sets it on the parsed configuration (the plant stays).
  if (backend == "hardware") config.actuators.at(0).backend = service::BackendKind::kHardware;
  Actuator actuator(config.actuators.at(0), config.rt);
  actuator.mode_in.write(ModeCommand{service::State::kDisabled, 1, 2.0});
  TelemetrySample sample;
  std::uint64_t cycle = 0;
  auto step = [&](std::int64_t latency_ns) {
    rt::CycleInfo info;
    info.cycle = ++cycle;
    info.scheduled_ns = static_cast<std::int64_t>(cycle) * 100'000;
    info.latency_ns = latency_ns;
    actuator.step(info, 0, &sample);
  };
  for (int i = 0; i < 10; ++i) step(0);
  step(9'000'000);
  EXPECT_EQ(actuator.feedback_out.read().latched_faults, 0u);
  step(30'000'000);
  const RtFeedback& fb = actuator.feedback_out.read();
  if (backend == "hardware") {
    EXPECT_EQ(fb.latched_faults, service::bit(service::Fault::kRtOverrun));
    EXPECT_STREQ(fb.fault_reason.data(),
                 "loop stalled 30 ms > rt.max_stall_s 10 ms (hardware backend)");
  } else {
    EXPECT_EQ(fb.latched_faults, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, StallFault, ::testing::Values("simulated", "hardware"));

}  // namespace
}  // namespace isa::daemon
