// Bad input from the network, against the real service: each class is rejected with its
// reason, the service keeps answering, and the actuator does not move.
#include <cmath>
#include <cstring>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kOwnerId = 0xbad0'0001;
constexpr std::uint64_t kStrangerId = 0xbad0'0002;

bool contains(const char* text, const char* part) {
  return std::strstr(text, part) != nullptr;
}

class BadInput : public ServiceProcess {
 protected:
  // The demand and the piston over the next 50 ms, as the largest distance from `from_m`.
  double largest_motion_m(TestClient& client, double from_m) {
    double largest = 0.0;
    for (int i = 0; i < 50; ++i) {
      const auto t = client.next_telemetry(100ms);
      if (!t) return INFINITY;
      largest = std::max({largest, std::abs(t->demand_position_m - from_m),
                          std::abs(t->piston_position_m - from_m)});
    }
    return largest;
  }
};

TEST_F(BadInput, EachClassIsRejectedWithItsReasonAndNothingMoves) {
  edit_config("setpoint_timeout_s: 0.05", "setpoint_timeout_s: 5.0");
  start_service();
  TestClient owner(domain_, kOwnerId, "owner");
  TestClient stranger(domain_, kStrangerId, "stranger");
  ASSERT_TRUE(owner.connect(20s));
  ASSERT_TRUE(stranger.connect(20s));
  ASSERT_TRUE(owner.claim_and_activate());
  const auto first = owner.next_telemetry(10s);
  ASSERT_TRUE(first);
  const double hold_m = first->demand_position_m;

  // Unknown actuator.
  auto r = owner.command(isa_v2_STATE_COMMAND_HOLD, 999);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_UNKNOWN_ACTUATOR);
  EXPECT_TRUE(contains(r->reason, "actuator_id = 999")) << r->reason;
  // A command number outside the enumeration: Cyclone's deserializer drops the sample (it
  // checks enum values), so it never reaches the service and gets no answer; the service's
  // own check stays for other vendors' stacks.
  r = owner.command(static_cast<isa_v2_StateCommandKind>(17), kActuatorId, {}, 500ms);
  EXPECT_FALSE(r) << "answered: " << r->reason;
  // A repeated (stale) request id.
  const std::uint64_t used = owner.next_request_id();
  r = owner.command(isa_v2_STATE_COMMAND_ACTIVATE, kActuatorId, used);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_ACCEPTED) << r->reason;
  r = owner.command(isa_v2_STATE_COMMAND_HOLD, kActuatorId, used);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_DUPLICATE);
  EXPECT_EQ(r->state_after, isa_v2_STATE_ACTIVE);
  EXPECT_TRUE(contains(r->reason, "request_id")) << r->reason;
  // A command from a client that does not own the actuator.
  r = stranger.command(isa_v2_STATE_COMMAND_DISABLE);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_EQ(r->state_after, isa_v2_STATE_ACTIVE);

  // Tuning out of range, and a controller switch while ACTIVE.
  isa_v2_TuningRequest tuning{};
  tuning.actuator_id = kActuatorId;
  tuning.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  tuning.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  tuning.has_smc = true;
  tuning.smc = {2000.0, 500.0, 1.48, 0.32, isa_v2_INVERSION_PIECEWISE};
  auto tr = owner.tune(tuning);
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_TRUE(contains(tr->reason, "lambda_rad_s = 2000")) << tr->reason;
  tuning.has_smc = false;
  tuning.controller_kind = isa_v2_CONTROLLER_LINEAR;
  tr = owner.tune(tuning);
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->code, isa_v2_RESULT_REJECTED_STATE);
  EXPECT_TRUE(contains(tr->reason, "DISABLED or HOLD")) << tr->reason;
  tuning.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  tuning.smc = {1.0, NAN, 1.48, 0.32, isa_v2_INVERSION_PIECEWISE};
  tuning.has_smc = true;
  tr = owner.tune(tuning);
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->code, isa_v2_RESULT_REJECTED_INVALID);
  EXPECT_TRUE(contains(tr->reason, "eta_m_s3 = nan")) << tr->reason;
  tuning.has_smc = false;

  // Setpoints: NaN, out of stroke, from a stranger, and a flood of them: none moves it.
  owner.send_setpoint(NAN);
  owner.send_setpoint(0.5);
  owner.send_setpoint(-0.01);
  stranger.send_setpoint(hold_m + 0.01);
  for (int i = 0; i < 20'000; ++i) stranger.send_setpoint(hold_m + 0.01);
  EXPECT_LT(largest_motion_m(owner, hold_m), 20e-6);
  // The stream has no result topic: Status counts the refusals and gives the last reason.
  // (Best-effort keep-last 32: most of a flood is overwritten in the service's reader before
  // it is taken, by design, so only some of the 20 004 are counted.)
  const auto counted = owner.wait_status(5s, [](const isa_v2_Status& s) {
    return s.rejected_setpoints > 0 && s.last_rejected_setpoint_client_id == kStrangerId;
  });
  ASSERT_TRUE(counted) << "Status never counted the rejected setpoints";
  std::printf("setpoints rejected and counted in Status: %llu of 20004 sent\n",
              static_cast<unsigned long long>(counted->rejected_setpoints));
  EXPECT_TRUE(contains(counted->last_setpoint_rejection, "not the owner"))
      << counted->last_setpoint_rejection;
  // Still answering, still ACTIVE, still the owner's.
  r = owner.command(isa_v2_STATE_COMMAND_ACTIVATE);
  ASSERT_TRUE(r) << "no answer after the flood";
  EXPECT_EQ(r->code, isa_v2_RESULT_ACCEPTED) << r->reason;
  EXPECT_EQ(r->state_after, isa_v2_STATE_ACTIVE);
  // And a valid tuning is still taken.
  tuning.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  tuning.has_smc = true;
  tuning.smc = {2 * M_PI * 40.0, 500.0, 1.48, 0.32, isa_v2_INVERSION_PIECEWISE};
  tr = owner.tune(tuning);
  ASSERT_TRUE(tr);
  EXPECT_EQ(tr->code, isa_v2_RESULT_ACCEPTED) << tr->reason;
  const auto status = owner.wait_status(5s, [](const isa_v2_Status& s) {
    return std::abs(s.smc.lambda_rad_s - 2 * M_PI * 40.0) < 1e-9;
  });
  EXPECT_TRUE(status) << "Status never showed the new tuning";
}

}  // namespace
}  // namespace isa::test
