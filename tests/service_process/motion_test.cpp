// Motion commands run inside the real service: MOVE_TO through the generator reaches its
// target (telemetry), a SWEEP reports its gain and phase per frequency, STOP ends a running
// sine (ABORTED) and itself completes at rest; motions outside ACTIVE and out-of-range ones
// are rejected with the reason.
#include <cmath>
#include <cstring>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0x0707'0001;

isa_v2_MotionCommand move_to(double target_m) {
  isa_v2_MotionCommand c{};
  c.kind = isa_v2_MOTION_MOVE_TO;
  c.target_position_m = target_m;
  return c;
}

// The quick start's sweep (tools/run-demo.sh): 0.5 mm, 5-80 Hz, at 34 mm. Its top frequencies
// are beyond the force limit, where the spool sits at its ends much of the time and the mean
// drifts; that is the demand's doing, not a limit cycle, and must not trip the
// sustained-oscillation check (it did: "~140 Hz, error 1.2 mm, spool at its ends 26.5%").
TEST_F(ServiceProcess, ASweepToTheForceLimitCompletesWithoutAFault) {
  start_service();
  TestClient client(domain_, kClientId, "sweep-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  auto end = client.motion(move_to(0.034), true);
  ASSERT_TRUE(end);
  ASSERT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;
  isa_v2_MotionCommand sweep{};
  sweep.kind = isa_v2_MOTION_SWEEP;
  sweep.centre_position_m = 0.034;
  sweep.amplitude_m = 0.5e-3;
  sweep.start_frequency_Hz = 5.0;
  sweep.stop_frequency_Hz = 80.0;
  sweep.frequency_count = 10;
  sweep.settle_cycles = 3;  // isactl's defaults
  sweep.measure_cycles = 5;
  end = client.motion(sweep, true, 60s);
  ASSERT_TRUE(end);
  ASSERT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;
  EXPECT_EQ(end->sweep.size(), 10u);
  EXPECT_TRUE(client.wait_status(5s, [](const isa_v2_Status& st) {
    return st.state == isa_v2_STATE_ACTIVE && st.latched_faults == 0;
  }));
}

TEST_F(ServiceProcess, MoveToReachesTheTargetAndASweepReportsItsResponse) {
  start_service();
  TestClient client(domain_, kClientId, "motion-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());

  auto end = client.motion(move_to(0.060), true);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;
  // The generator has come to rest on the target; the piston follows within the SMC's
  // steady error (tens of um with friction).
  double piston_m = 0.0, demand_m = 0.0;
  for (int i = 0; i < 100; ++i) {
    const auto t = i == 0 ? client.fresh_telemetry(1s) : client.next_telemetry(1s);
    ASSERT_TRUE(t);
    piston_m = t->piston_position_m;
    demand_m = t->demand_position_m;
  }
  EXPECT_NEAR(demand_m, 0.060, 1e-6);
  EXPECT_NEAR(piston_m, 0.060, 100e-6);

  isa_v2_MotionCommand sweep{};
  sweep.kind = isa_v2_MOTION_SWEEP;
  sweep.centre_position_m = 0.060;
  sweep.amplitude_m = 0.5e-3;
  sweep.start_frequency_Hz = 2.0;
  sweep.stop_frequency_Hz = 40.0;
  sweep.frequency_count = 5;
  sweep.settle_cycles = 2;
  sweep.measure_cycles = 3;
  end = client.motion(sweep, true, 30s);
  ASSERT_TRUE(end);
  ASSERT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;
  ASSERT_EQ(end->sweep.size(), 5u);
  EXPECT_NEAR(end->sweep.front().frequency_Hz, 2.0, 1e-9);
  EXPECT_NEAR(end->sweep.back().frequency_Hz, 40.0, 1e-9);
  // Well inside the closed loop's bandwidth (~56 Hz at 1 mm, README): unity gain, little lag.
  EXPECT_NEAR(end->sweep.front().gain, 1.0, 0.05);
  EXPECT_LT(std::abs(end->sweep.front().phase_rad), 0.2);
  for (const isa_v2_SweepPoint& p : end->sweep) {
    std::printf("sweep: %6.2f Hz  gain %.3f  phase %7.1f deg\n", p.frequency_Hz, p.gain,
                p.phase_rad * 180.0 / M_PI);
    EXPECT_TRUE(std::isfinite(p.gain) && std::isfinite(p.phase_rad));
  }
}

TEST_F(ServiceProcess, StopEndsARunningSineAndBadMotionsAreRejected) {
  start_service();
  TestClient client(domain_, kClientId, "motion-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  ASSERT_TRUE(client.command(isa_v2_STATE_COMMAND_HOLD));
  ASSERT_TRUE(
      client.wait_status(5s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_HOLD; }));
  auto first = client.motion(move_to(0.05), false);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->code, isa_v2_RESULT_REJECTED_STATE) << first->reason;
  ASSERT_TRUE(client.command(isa_v2_STATE_COMMAND_ACTIVATE));

  isa_v2_MotionCommand sine{};
  sine.kind = isa_v2_MOTION_SINE;
  sine.centre_position_m = 0.05;
  sine.amplitude_m = 0.08;  // centre + amplitude beyond the soft limits
  sine.frequency_Hz = 2.0;
  first = client.motion(sine, false);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_NE(first->reason.find("amplitude_m"), std::string::npos) << first->reason;
  sine.amplitude_m = 2e-3;
  sine.duration_s = 0.0;  // until stopped
  first = client.motion(sine, false);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->code, isa_v2_RESULT_ACCEPTED) << first->reason;
  const std::uint64_t sine_request = client.last_request_id();
  bool moving = false;
  for (int i = 0; i < 2000 && !moving; ++i) {
    const auto t = client.next_telemetry(1s);
    moving = t && std::abs(t->demand_velocity_m_s) > 5e-3;
  }
  ASSERT_TRUE(moving) << "the sine never moved the demand";

  isa_v2_MotionCommand stop{};
  stop.kind = isa_v2_MOTION_STOP;
  const auto stopped = client.motion(stop, true);
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->code, isa_v2_RESULT_COMPLETED) << stopped->reason;
  const auto sine_end = client.motion_end(sine_request, 1s);
  ASSERT_TRUE(sine_end) << "no end for the sine";
  EXPECT_EQ(sine_end->code, isa_v2_RESULT_ABORTED);
  const auto t = client.fresh_telemetry(1s);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->state, isa_v2_STATE_ACTIVE);  // STOP stays ACTIVE
  EXPECT_LT(std::abs(t->demand_velocity_m_s), 1e-3);
}

}  // namespace
}  // namespace isa::test
