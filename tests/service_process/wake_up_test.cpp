// Every request reader wakes the command loop (issue 10 item 5: the motion command reader had
// not been attached to the waitset, so a motion command waited for the next poll). With the
// loop's poll period set to a minute, each kind of request must still be answered at once:
// an answer at all within 5 s, not a latency figure.
#include <sys/wait.h>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0x5a5a'0001;
constexpr auto kAnswerBound = 5s;  // << the 60 s poll period

TEST_F(ServiceProcess, EveryRequestWakesTheCommandLoop) {
  start_service({"--command-poll-ms", "60000"});
  TestClient client(domain_, kClientId, "wake-up-test");
  ASSERT_TRUE(client.connect(20s));
  // Ownership and state commands (claim_and_activate waits up to 10 s for each answer).
  ASSERT_TRUE(client.claim_and_activate());

  isa_v2_MotionCommand move{};
  move.kind = isa_v2_MOTION_MOVE_TO;
  move.target_position_m = 0.055;
  const auto motion = client.motion(move, false, kAnswerBound);
  ASSERT_TRUE(motion) << "no answer to a motion command within 5 s (poll period 60 s)";
  EXPECT_EQ(motion->code, isa_v2_RESULT_ACCEPTED) << motion->reason;

  isa_v2_TuningRequest tuning{};
  tuning.actuator_id = kActuatorId;
  tuning.controller_kind = isa_v2_CONTROLLER_SLIDING_MODE;
  tuning.demand_source = isa_v2_DEMAND_CONSTRAINED_TRAJECTORY;
  const auto tuned = client.tune(tuning, kAnswerBound);
  ASSERT_TRUE(tuned) << "no answer to a tuning request within 5 s (poll period 60 s)";

  const std::uint64_t stop = client.send_all_stop(kActuatorId);
  EXPECT_EQ(client.all_stop_results(stop, 1, kAnswerBound).size(), 1u)
      << "no answer to an all-stop within 5 s (poll period 60 s)";
}

TEST_F(ServiceProcess, CommandPollPeriodOutOfRangeIsRefused) {
  pid_ = spawn({ISA_SERVICE_EXE, "--config", config_path_, "--command-poll-ms", "0"});
  ASSERT_GT(pid_, 0);
  const auto status = wait_exit(pid_, 20s);
  ASSERT_TRUE(status);
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_NE(WEXITSTATUS(*status), 0);
}

}  // namespace
}  // namespace isa::test
