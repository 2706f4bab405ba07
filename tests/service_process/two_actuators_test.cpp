// One service hosting two actuators in one RT loop: each has its own owner, state and
// telemetry; moving one leaves the other where it holds.
#include <cmath>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

TEST_F(ServiceProcess, TwoActuatorsAreIndependent) {
  const std::uint32_t second_id = kActuatorId + 1;
  add_actuator(second_id, "rig2");
  start_service();
  TestClient first(domain_, 0x2a2a'0001, "first", kActuatorId);
  TestClient second(domain_, 0x2a2a'0002, "second", second_id);
  ASSERT_TRUE(first.connect(20s));
  ASSERT_TRUE(second.connect(20s));
  ASSERT_TRUE(first.claim_and_activate());
  ASSERT_TRUE(second.claim_and_activate());  // another actuator: another owner is fine
  const auto refused = first.ownership(isa_v2_OWNERSHIP_CLAIM, second_id);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->last_code, isa_v2_RESULT_REJECTED_NOT_OWNER);

  const auto before = first.fresh_telemetry(5s);
  ASSERT_TRUE(before);
  isa_v2_MotionCommand move{};
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = 0.070;
  const auto end = second.motion(move, true);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->code, isa_v2_RESULT_COMPLETED) << end->reason;
  const auto moved = second.fresh_telemetry(5s);
  const auto held = first.fresh_telemetry(5s);
  ASSERT_TRUE(moved && held);
  EXPECT_EQ(moved->actuator_id, second_id);
  EXPECT_EQ(held->actuator_id, kActuatorId);
  EXPECT_NEAR(moved->demand_position_m, 0.070, 1e-6);
  EXPECT_NEAR(held->demand_position_m, before->demand_position_m, 1e-9);
  EXPECT_EQ(held->state, isa_v2_STATE_ACTIVE);
  const auto status = second.wait_status(
      5s, [](const isa_v2_Status& s) { return std::string(s.actuator_name) == "rig2"; });
  EXPECT_TRUE(status);
}

}  // namespace
}  // namespace isa::test
