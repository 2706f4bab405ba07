// Issue 10 items 3 and 4, in the real service:
//  - a setpoint while a motion command runs is refused by the DDS side with the reason (and
//    counted in Status), so it does not arm the setpoint watchdog: the motion completes.
//    Before the fix the setpoint was accepted, ignored by the RT side, and the watchdog
//    aborted the motion 50 ms after the last one;
//  - a burst of timed setpoints, written back to back, reaches the RT side whole and in
//    order: the demand passes through the burst's middle point. Before the fix the
//    latest-value mailbox kept only the newest of each drained batch.
#include <algorithm>
#include <cstring>
#include <thread>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0xabcd'0301;

TEST_F(ServiceProcess, SetpointsWhileAMotionRunsAreRefusedWithTheReasonAndTheMotionCompletes) {
  start_service();
  TestClient client(domain_, kClientId, "setpoint-rules-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  const auto t = client.fresh_telemetry(5s);
  ASSERT_TRUE(t);

  isa_v2_MotionCommand move{};
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = t->piston_position_m > 0.05 ? 0.03 : 0.07;
  move.max_velocity_m_s = 0.04;  // about 0.5 s of travel: the setpoints below come inside it
  const auto accepted = client.motion(move, false);
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->code, isa_v2_RESULT_ACCEPTED) << accepted->reason;
  const std::uint64_t motion_request = client.last_request_id();

  constexpr int kSetpoints = 50;
  for (int i = 0; i < kSetpoints; ++i) {
    client.send_setpoint(t->piston_position_m);
    std::this_thread::sleep_for(2ms);
  }
  const auto end = client.motion_end(motion_request, 10s);
  ASSERT_TRUE(end) << "no end of the motion";
  EXPECT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;

  const auto status =
      client.wait_status(5s, [](const isa_v2_Status& s) { return s.rejected_setpoints > 0; });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->state, isa_v2_STATE_ACTIVE) << status->transition_reason;
  // Best effort on loopback: nearly all arrive; every one that did was refused.
  EXPECT_GE(status->rejected_setpoints, kSetpoints * 8u / 10u);
  EXPECT_LE(status->rejected_setpoints, static_cast<std::uint64_t>(kSetpoints));
  EXPECT_NE(std::strstr(status->last_setpoint_rejection, "a motion command (request "), nullptr)
      << status->last_setpoint_rejection;
  EXPECT_EQ(status->rt_refused_setpoints, 0u);
  EXPECT_EQ(status->dropped_setpoints, 0u);
}

TEST_F(ServiceProcess, ABurstOfTimedSetpointsReachesTheRtSideWholeAndInOrder) {
  edit_config("setpoint_timeout_s: 0.05", "setpoint_timeout_s: 2.0");
  start_service();
  TestClient client(domain_, kClientId, "setpoint-burst-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  const auto t = client.fresh_telemetry(5s);
  ASSERT_TRUE(t);
  const double base_m = std::clamp(t->piston_position_m, 0.02, 0.08);

  // 13 raw points 20 ms apart, 100 ms ahead: up 6 mm to the middle one and back.
  constexpr int kPoints = 13;
  constexpr double kStep_m = 0.001;
  const std::int64_t first_ns = monotonic_ns() + 100'000'000;
  for (int k = 0; k < kPoints; ++k) {
    isa_v2_Setpoint sp{};
    sp.actuator_id = kActuatorId;
    sp.client_id = client.client_id();
    sp.sequence_number = static_cast<std::uint64_t>(k + 1);
    sp.time_ns = first_ns + k * 20'000'000LL;
    sp.position_m = base_m + kStep_m * (k <= 6 ? k : 12 - k);
    sp.use_generator = false;
    ASSERT_EQ(client.setpoint_writer().write(sp), DDS_RETCODE_OK);
  }
  const double peak_m = base_m + 6 * kStep_m;
  double max_demand_m = 0.0;
  const std::int64_t until_ns = first_ns + kPoints * 20'000'000LL + 50'000'000;
  while (monotonic_ns() < until_ns) {
    const auto sample = client.next_telemetry(1s);
    ASSERT_TRUE(sample);
    max_demand_m = std::max(max_demand_m, sample->demand_position_m);
  }
  // Telemetry at 1 kHz on a 1 mm / 20 ms ramp: within 50 um of the peak.
  EXPECT_GE(max_demand_m, peak_m - 60e-6) << "the burst's middle points did not reach the demand";
  EXPECT_LE(max_demand_m, peak_m + 1e-9);

  const auto status = client.wait_status(5s, [](const isa_v2_Status&) { return true; });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->dropped_setpoints, 0u);
  EXPECT_EQ(status->rt_refused_setpoints, 0u);
  EXPECT_EQ(status->rejected_setpoints, 0u) << status->last_setpoint_rejection;
}

}  // namespace
}  // namespace isa::test
