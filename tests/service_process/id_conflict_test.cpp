// Two services hosting one actuator id on one domain (issue 10 item 1, a wiring mistake):
// each notices the other's Status, says so in its own Status (naming the other's pid),
// refuses that id's claims and commands with REJECTED_CONFLICT, and brings a running motion
// to HOLD; an all-stop still acts on both. When one leaves, the other takes commands again.
#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kOwnerId = 0x0c0f'0001, kOtherId = 0x0c0f'0002;

TEST_F(ServiceProcess, SameActuatorIdOnTwoServicesIsRefusedByBothAndStopsTheMotion) {
  start_service();
  TestClient owner(domain_, kOwnerId, "conflict-owner");
  ASSERT_TRUE(owner.connect(20s));
  ASSERT_TRUE(owner.claim_and_activate());
  isa_v2_MotionCommand sine{};
  sine.kind = isa_v2_MOTION_SINE;
  sine.centre_position_m = 0.050;
  sine.amplitude_m = 0.002;
  sine.frequency_Hz = 1.0;
  sine.duration_s = 0.0;  // until stopped
  const auto started = owner.motion(sine, false);
  ASSERT_TRUE(started);
  ASSERT_EQ(started->code, isa_v2_RESULT_ACCEPTED) << started->reason;
  const std::uint64_t sine_request = owner.last_request_id();
  bool moving = false;
  for (int i = 0; i < 500 && !moving; ++i) {
    const auto t = owner.next_telemetry(100ms);
    moving = t && t->state == isa_v2_STATE_ACTIVE && std::abs(t->demand_velocity_m_s) > 0.005;
  }
  ASSERT_TRUE(moving) << "the sine never moved";

  const std::int64_t second_started_ns = monotonic_ns();
  const pid_t second = start_other_service();
  ASSERT_GT(second, 0);
  const std::string first_pid = "pid " + std::to_string(pid_);
  const std::string second_pid = "pid " + std::to_string(second);

  // Both report the conflict, each naming the other.
  std::int64_t first_saw_ns = 0, second_saw_ns = 0;
  const auto both = owner.wait_status(20s, [&](const isa_v2_Status& s) {
    if (s.service_pid == static_cast<std::uint32_t>(pid_) && contains(s.conflict, second_pid) &&
        first_saw_ns == 0)
      first_saw_ns = monotonic_ns();
    if (s.service_pid == static_cast<std::uint32_t>(second) && contains(s.conflict, first_pid) &&
        second_saw_ns == 0)
      second_saw_ns = monotonic_ns();
    return first_saw_ns != 0 && second_saw_ns != 0;
  });
  ASSERT_TRUE(both) << "first saw it: " << (first_saw_ns != 0)
                    << ", second saw it: " << (second_saw_ns != 0);
  std::printf(
      "conflict in Status %.1f ms (first service) and %.1f ms (second) after the second "
      "was spawned\n",
      (first_saw_ns - second_started_ns) / 1e6, (second_saw_ns - second_started_ns) / 1e6);

  // The running motion on the first is brought to HOLD, the reason names the other service.
  const auto held = owner.wait_status(10s, [&](const isa_v2_Status& s) {
    return s.service_pid == static_cast<std::uint32_t>(pid_) && s.state == isa_v2_STATE_HOLD;
  });
  ASSERT_TRUE(held) << "the first service's motion was not brought to HOLD";
  EXPECT_TRUE(contains(held->transition_reason, "conflict")) << held->transition_reason;
  EXPECT_TRUE(contains(held->transition_reason, second_pid)) << held->transition_reason;
  const auto ended = owner.motion_end(sine_request, 5s);
  ASSERT_TRUE(ended);
  EXPECT_EQ(ended->code, isa_v2_RESULT_ABORTED) << ended->reason;

  // A claim by another client is refused (by whichever answers; both keep their owner), and
  // a state command is refused by both services, each naming the other.
  TestClient other(domain_, kOtherId, "conflict-other");
  ASSERT_TRUE(other.connect(20s));
  const auto claim = other.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(claim);
  EXPECT_EQ(claim->last_code, isa_v2_RESULT_REJECTED_CONFLICT) << claim->last_reason;
  EXPECT_NE(claim->owner_client_id, kOtherId);
  const auto refused = owner.command_results(isa_v2_STATE_COMMAND_ACTIVATE, 2, 5s);
  ASSERT_EQ(refused.size(), 2u) << "not both services answered the state command";
  for (const isa_v2_StateCommandResult& r : refused)
    EXPECT_EQ(r.code, isa_v2_RESULT_REJECTED_CONFLICT) << r.reason;
  EXPECT_TRUE((contains(refused[0].reason, first_pid) && contains(refused[1].reason, second_pid)) ||
              (contains(refused[0].reason, second_pid) && contains(refused[1].reason, first_pid)))
      << refused[0].reason << " / " << refused[1].reason;

  // An all-stop is not refused for the conflict: both answer.
  const std::uint64_t stop = other.send_all_stop(kActuatorId);
  const auto results = other.all_stop_results(stop, 2, 5s);
  ASSERT_EQ(results.size(), 2u);
  for (const isa_v2_AllStopResult& r : results) EXPECT_EQ(r.code, isa_v2_RESULT_ACCEPTED);

  // The second leaves: the first takes commands again once the second's Status is gone.
  const std::int64_t sigterm_ns = monotonic_ns();
  ASSERT_EQ(kill(second, SIGTERM), 0);
  const auto resolved = owner.wait_status(10s, [&](const isa_v2_Status& s) {
    return s.service_pid == static_cast<std::uint32_t>(pid_) && s.conflict[0] == '\0';
  });
  ASSERT_TRUE(resolved) << "the conflict did not end after the second service left";
  std::printf("conflict ended %.1f ms after SIGTERM to the second service\n",
              (monotonic_ns() - sigterm_ns) / 1e6);
  const auto second_exit = wait_exit(second, 20s);
  ASSERT_TRUE(second_exit);
  EXPECT_TRUE(WIFEXITED(*second_exit) && WEXITSTATUS(*second_exit) == 0);
  const auto activated = owner.command(isa_v2_STATE_COMMAND_ACTIVATE);
  ASSERT_TRUE(activated);
  EXPECT_EQ(activated->code, isa_v2_RESULT_ACCEPTED) << activated->reason;
}

// An older service publishes only isa/v1/status (no host, no pid): still a conflict, named as
// such; it ends when that writer goes away.
TEST_F(ServiceProcess, AnOlderServicesV1StatusForTheSameIdIsAConflictUntilItLeaves) {
  start_service();
  TestClient client(domain_, kOwnerId, "conflict-v1");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(
      client.wait_status(20s, [](const isa_v2_Status& s) { return s.conflict[0] == '\0'; }));
  {
    idl::Participant older(domain_);
    idl::Topic<isa_v1_Status> topic(older);
    idl::Writer<isa_v1_Status> writer(older, topic);
    isa_v1_Status status{};
    status.actuator_id = kActuatorId;
    status.state = isa_v1_STATE_DISABLED;
    ASSERT_TRUE(writer.wait_for_readers(1, DDS_SECS(20)));
    ASSERT_GE(writer.write(status), 0);
    const auto conflict = client.wait_status(
        10s, [](const isa_v2_Status& s) { return contains(s.conflict, "older service"); });
    ASSERT_TRUE(conflict) << "a v1 Status for the same id was not taken as a conflict";
    const auto claim = client.ownership(isa_v2_OWNERSHIP_CLAIM);
    ASSERT_TRUE(claim);
    EXPECT_EQ(claim->last_code, isa_v2_RESULT_REJECTED_CONFLICT) << claim->last_reason;
  }  // the older service's participant is deleted: its Status instance is gone
  EXPECT_TRUE(client.wait_status(10s, [](const isa_v2_Status& s) { return s.conflict[0] == '\0'; }))
      << "the conflict did not end when the older service left";
  const auto claim = client.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(claim);
  EXPECT_EQ(claim->last_code, isa_v2_RESULT_ACCEPTED) << claim->last_reason;
}

}  // namespace
}  // namespace isa::test
