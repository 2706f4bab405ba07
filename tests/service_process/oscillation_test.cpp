// Issue 10 item 21 in the real service: a lambda beyond the configured lambda_max (2 pi 50)
// is refused without the override, staged with it while ACTIVE (Status.tuning_warning says
// so), and the chattering it causes (2 pi 150 on the shipped plant) trips the
// sustained-oscillation fault, with its reason, within the stated time.
#include <cstdio>
#include <cstring>
#include <numbers>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0xabcd'2101;
// Stated: the check holds its condition 100 ms after a 50 ms window (136 ms in simulated
// time, tests/supervision); plus the DDS side's poll and a loaded host.
constexpr std::int64_t kDetectWithin_ns = 1'000'000'000;

TEST_F(ServiceProcess, LambdaBeyondLambdaMaxNeedsTheOverrideAndItsChatterTripsTheFault) {
  start_service();
  TestClient client(domain_, kClientId, "oscillation-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());

  isa_v2_TuningRequest tuning{};
  tuning.actuator_id = kActuatorId;
  tuning.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  tuning.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  tuning.has_smc = true;
  tuning.smc = {2.0 * std::numbers::pi * 150.0, 500.0, 1.48, 0.32, isa_v2_INVERSION_PIECEWISE};
  auto r = client.tune(tuning);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_NE(std::strstr(r->reason, "allow_beyond_lambda_max"), nullptr) << r->reason;

  tuning.allow_beyond_lambda_max = true;
  r = client.tune(tuning);
  const std::int64_t staged_ns = monotonic_ns();
  ASSERT_TRUE(r);
  ASSERT_EQ(r->code, isa_v2_RESULT_ACCEPTED) << r->reason;
  // A 1 mm move excites the loop (holding still it chatters too, in every run seen but one
  // under a full parallel ctest, where it may have stayed quiet).
  const auto t = client.fresh_telemetry(2s);
  ASSERT_TRUE(t);
  isa_v2_MotionCommand move{};
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = t->piston_position_m + 0.001;
  const auto moved = client.motion(move, false);
  ASSERT_TRUE(moved);

  const auto fault =
      client.wait_status(5s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_FAULT; });
  ASSERT_TRUE(fault) << "no FAULT after staging lambda 2 pi 150";
  EXPECT_EQ(fault->latched_faults, isa_v2_FAULT_SUSTAINED_OSCILLATION) << fault->transition_reason;
  EXPECT_NE(std::strstr(fault->transition_reason, "sustained oscillation"), nullptr)
      << fault->transition_reason;
  EXPECT_NE(std::strstr(fault->tuning_warning, "beyond lambda_max_rad_s"), nullptr)
      << fault->tuning_warning;
  const std::int64_t detected_ns = fault->transition_time_ns - staged_ns;
  EXPECT_LT(detected_ns, kDetectWithin_ns);
  std::printf("oscillation fault %.1f ms after the tuning result: %s\n", detected_ns * 1e-6,
              fault->transition_reason);
}

}  // namespace
}  // namespace isa::test
