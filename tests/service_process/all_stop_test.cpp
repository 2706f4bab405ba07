// The all-stop (issue 10 item 22): any client, without a claim, stops an actuator someone
// else owns and moves (QUICK_STOP to HOLD, the reason naming the sender) and hears one
// AllStopResult per addressed actuator; an id the service does not host gets no answer
// from it; ALL_ACTUATORS addresses every actuator it hosts.
#include <cmath>
#include <cstring>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kOwnerId = 0x0a11'0001, kOperatorId = 0x0a11'0002;

// An owner that moves the actuator and an operator console without a claim.
struct OwnerAndOperator {
  explicit OwnerAndOperator(dds_domainid_t domain)
      : owner(domain, kOwnerId, "all-stop-owner"),
        operator_console(domain, kOperatorId, "operator-console") {}

  // Both connected, the owner's actuator ACTIVE, and a move-to at `max_velocity_m_s` accepted.
  bool start_move(double target_m, double max_velocity_m_s) {
    if (!owner.connect(20s) || !operator_console.connect(20s) || !owner.claim_and_activate())
      return false;
    isa_v2_MotionCommand move{};
    move.kind = isa_v2_MOTION_MOVE_TO;
    move.target_position_m = target_m;
    move.max_velocity_m_s = max_velocity_m_s;
    const auto started = owner.motion(move, false);
    EXPECT_TRUE(started && started->code == isa_v2_RESULT_ACCEPTED)
        << (started ? started->reason : "no answer to the move");
    return started && started->code == isa_v2_RESULT_ACCEPTED;
  }

  TestClient owner;
  TestClient operator_console;
};

TEST_F(ServiceProcess, AllStopFromAnyClientBringsAnOwnedMotionToHold) {
  start_service();
  OwnerAndOperator clients(domain_);
  TestClient& owner = clients.owner;
  TestClient& operator_console = clients.operator_console;
  // ~0.8 s for 40 mm: still moving when the stop comes.
  ASSERT_TRUE(clients.start_move(0.090, 0.05));
  const std::uint64_t move_request = owner.last_request_id();
  bool moving = false;
  for (int i = 0; i < 500 && !moving; ++i) {
    const auto t = owner.next_telemetry(100ms);
    moving = t && std::abs(t->demand_velocity_m_s) > 0.02;
  }
  ASSERT_TRUE(moving) << "the move never picked up speed";

  const std::int64_t sent_ns = monotonic_ns();
  const std::uint64_t request = operator_console.send_all_stop(kActuatorId);
  const auto results = operator_console.all_stop_results(request, 1, 5s);
  ASSERT_EQ(results.size(), 1u);
  const isa_v2_AllStopResult& r = results.front();
  EXPECT_EQ(r.actuator_id, kActuatorId);
  EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED) << r.reason;
  EXPECT_EQ(r.state_before, isa_v2_STATE_ACTIVE);
  EXPECT_EQ(r.state_after, isa_v2_STATE_STOPPING);
  EXPECT_TRUE(contains(r.reason, "operator-console")) << r.reason;
  EXPECT_TRUE(contains(r.reason, std::to_string(kOperatorId))) << r.reason;

  const auto held = owner.wait_status(5s, [](const isa_v2_Status& s) {
    return s.state == isa_v2_STATE_HOLD && s.previous_state == isa_v2_STATE_STOPPING;
  });
  ASSERT_TRUE(held) << "no STOPPING -> HOLD after the all-stop";
  std::printf("all-stop sent -> HOLD in Status: %.1f ms\n", (monotonic_ns() - sent_ns) / 1e6);
  EXPECT_TRUE(contains(held->transition_reason, "operator-console")) << held->transition_reason;
  EXPECT_EQ(held->owner_client_id, kOwnerId);  // the owner keeps its rights
  const auto ended = owner.motion_end(move_request, 5s);
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->code, isa_v2_RESULT_ABORTED) << ended->reason;

  // At rest already: accepted, the state stays.
  const std::uint64_t again = operator_console.send_all_stop(kActuatorId);
  const auto at_rest = operator_console.all_stop_results(again, 1, 5s);
  ASSERT_EQ(at_rest.size(), 1u);
  EXPECT_EQ(at_rest.front().code, isa_v2_RESULT_ACCEPTED);
  EXPECT_EQ(at_rest.front().state_after, isa_v2_STATE_HOLD);

  // An id this service does not host: no answer from it.
  const std::uint64_t elsewhere = operator_console.send_all_stop(kActuatorId + 7);
  EXPECT_TRUE(operator_console.all_stop_results(elsewhere, 1, 1s).empty());
}

TEST_F(ServiceProcess, AllStopForAllActuatorsAnswersForEachHostedActuator) {
  const std::uint32_t second_id = kActuatorId + 1;
  add_actuator(second_id, "rig2");
  start_service();
  TestClient operator_console(domain_, kOperatorId, "operator-console");
  ASSERT_TRUE(operator_console.connect(20s));
  ASSERT_TRUE(operator_console.wait_status(
      20s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_DISABLED; }));
  const std::uint64_t request = operator_console.send_all_stop(isa_v2_ALL_ACTUATORS);
  const auto results = operator_console.all_stop_results(request, 2, 5s);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_NE(results[0].actuator_id, results[1].actuator_id);
  for (const isa_v2_AllStopResult& r : results) {
    EXPECT_TRUE(r.actuator_id == kActuatorId || r.actuator_id == second_id) << r.actuator_id;
    EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED) << r.reason;
    EXPECT_EQ(r.state_after, isa_v2_STATE_DISABLED);  // at rest: stays
  }
}

// An all-stop during a gentle STOPPING (a HOLD command: 2 m/s^2 in the test configuration)
// brakes at the quick-stop deceleration (20 m/s^2) from there: the rest of the stop takes
// well under the time the gentle one would (plant time, which catch_up keeps exact).
TEST_F(ServiceProcess, AllStopDuringAGentleStopBrakesAtTheQuickStopRate) {
  constexpr double kGentle_m_s2 = 2.0;
  start_service();
  OwnerAndOperator clients(domain_);
  TestClient& owner = clients.owner;
  TestClient& operator_console = clients.operator_console;
  ASSERT_TRUE(clients.start_move(0.095, 0.2));
  bool fast = false;
  for (int i = 0; i < 1000 && !fast; ++i) {
    const auto t = owner.next_telemetry(100ms);
    fast = t && std::abs(t->demand_velocity_m_s) > 0.15;
  }
  ASSERT_TRUE(fast) << "the move never reached 0.15 m/s";
  const auto hold = owner.command(isa_v2_STATE_COMMAND_HOLD);
  ASSERT_TRUE(hold);
  ASSERT_EQ(hold->state_after, isa_v2_STATE_STOPPING) << hold->reason;

  const std::uint64_t request = operator_console.send_all_stop(kActuatorId);
  const auto results = operator_console.all_stop_results(request, 1, 5s);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results.front().code, isa_v2_RESULT_ACCEPTED) << results.front().reason;
  EXPECT_EQ(results.front().state_before, isa_v2_STATE_STOPPING);
  EXPECT_EQ(results.front().state_after, isa_v2_STATE_STOPPING);
  EXPECT_TRUE(contains(results.front().reason, "quick-stop deceleration"))
      << results.front().reason;
  const auto first = owner.fresh_telemetry(1s);
  ASSERT_TRUE(first);
  const double v0 = std::abs(first->demand_velocity_m_s);
  ASSERT_GT(v0, 0.05) << "the gentle stop had nearly ended before the all-stop";
  double rest_s = NAN;
  for (int i = 0; i < 5000 && std::isnan(rest_s); ++i) {
    const auto t = owner.next_telemetry(1s);
    ASSERT_TRUE(t);
    if (std::abs(t->demand_velocity_m_s) < 1e-4) rest_s = t->plant_time_s - first->plant_time_s;
  }
  ASSERT_FALSE(std::isnan(rest_s));
  std::printf("from %.3f m/s: at rest after %.1f ms of plant time (gentle: %.1f ms)\n", v0,
              rest_s * 1e3, v0 / kGentle_m_s2 * 1e3);
  EXPECT_LT(rest_s, 0.5 * v0 / kGentle_m_s2);
}

}  // namespace
}  // namespace isa::test
