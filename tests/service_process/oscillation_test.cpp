// Issue 10 item 21 in the real service: a lambda beyond the configured lambda_max (2 pi 50)
// is refused without the override, staged with it while ACTIVE (Status.tuning_warning says
// so), and the chattering it causes (2 pi 150 on the shipped plant) trips the
// sustained-oscillation fault, with its reason, within the stated time.
#include <cstdio>
#include <cstring>
#include <numbers>
#include <optional>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0xabcd'2101;
// Stated: the check holds its condition 100 ms after a 50 ms window (136 ms in simulated
// time, tests/supervision). Judged in plant time (telemetry's plant_time_s: catch_up keeps it
// exact), so a loaded host cannot stretch it.
constexpr double kDetectWithin_s = 1.0;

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
  ASSERT_TRUE(r);
  ASSERT_EQ(r->code, isa_v2_RESULT_ACCEPTED) << r->reason;
  // A 1 mm move excites the loop (holding still it chatters too, in every run seen but one
  // under a full parallel ctest, where it may have stayed quiet).
  const auto t = client.fresh_telemetry(2s);
  ASSERT_TRUE(t);
  const double staged_plant_s = t->plant_time_s;
  isa_v2_MotionCommand move{};
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = t->piston_position_m + 0.001;
  const auto moved = client.motion(move, false);
  ASSERT_TRUE(moved);

  std::optional<isa_v2_Telemetry> faulted;
  const auto give_up = Clock::now() + 5s;
  while (!faulted && Clock::now() < give_up) {
    const auto sample = client.next_telemetry(1s);
    if (sample && sample->state == isa_v2_STATE_FAULT) faulted = sample;
  }
  ASSERT_TRUE(faulted) << "no FAULT in telemetry after staging lambda 2 pi 150";
  const auto fault =
      client.wait_status(5s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_FAULT; });
  ASSERT_TRUE(fault) << "no FAULT after staging lambda 2 pi 150";
  EXPECT_EQ(fault->latched_faults, isa_v2_FAULT_SUSTAINED_OSCILLATION) << fault->transition_reason;
  EXPECT_NE(std::strstr(fault->transition_reason, "sustained oscillation"), nullptr)
      << fault->transition_reason;
  EXPECT_NE(std::strstr(fault->tuning_warning, "beyond lambda_max_rad_s"), nullptr)
      << fault->tuning_warning;
  const double detected_s = faulted->plant_time_s - staged_plant_s;
  EXPECT_LT(detected_s, kDetectWithin_s);
  std::printf("oscillation fault %.1f ms of plant time after the tuning result: %s\n",
              detected_s * 1e3, fault->transition_reason);
}

}  // namespace
}  // namespace isa::test
