// Control ownership against the real service: the owner's commands are taken, a second
// client's claim and commands are refused with the owner named, releasing while ACTIVE
// stops the motion, and when the owner dies its liveliness lease frees the actuator.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kOwnerId = 0x0e0e'0001;
constexpr std::uint64_t kOtherId = 0x0e0e'0002;

TEST_F(ServiceProcess, SecondClientIsRefusedAndReleaseWhileActiveStops) {
  start_service();
  TestClient owner(domain_, kOwnerId, "owner");
  TestClient other(domain_, kOtherId, "other");
  ASSERT_TRUE(owner.connect(20s));
  ASSERT_TRUE(other.connect(20s));
  ASSERT_TRUE(owner.claim_and_activate());

  const auto refused = other.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->last_code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_EQ(refused->owner_client_id, kOwnerId);
  EXPECT_NE(std::strstr(refused->last_reason, "owner"), nullptr) << refused->last_reason;
  const auto command = other.command(isa_v2_STATE_COMMAND_DISABLE);
  ASSERT_TRUE(command);
  EXPECT_EQ(command->code, isa_v2_RESULT_REJECTED_NOT_OWNER) << command->reason;
  EXPECT_EQ(command->state_after, isa_v2_STATE_ACTIVE);
  const auto release = other.ownership(isa_v2_OWNERSHIP_RELEASE);
  ASSERT_TRUE(release);
  EXPECT_EQ(release->last_code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_EQ(release->owner_client_id, kOwnerId);

  // The owner lets go while ACTIVE: the service stops the motion (STOPPING -> HOLD).
  const auto released = owner.ownership(isa_v2_OWNERSHIP_RELEASE);
  ASSERT_TRUE(released);
  EXPECT_EQ(released->last_code, isa_v2_RESULT_ACCEPTED) << released->last_reason;
  EXPECT_EQ(released->owner_client_id, 0u);
  const auto hold = owner.wait_status(5s, [](const isa_v2_Status& s) {
    return s.state == isa_v2_STATE_HOLD && s.owner_client_id == 0;
  });
  ASSERT_TRUE(hold) << "no HOLD after the owner released";
  const auto granted = other.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(granted);
  EXPECT_EQ(granted->owner_client_id, kOtherId) << granted->last_reason;
}

// The owner is a child process that claims and is then killed: after its liveliness lease
// (1 s) the service frees the actuator, and the survivor can claim it.
TEST_F(ServiceProcess, OwnersLeaseFreesTheActuatorWhenTheOwnerDies) {
  start_service();
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  // Forked before this process creates any DDS entity: the child gets its own Cyclone.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(ready[0]);
    TestClient owner(domain_, kOwnerId, "doomed-owner");
    const bool ok = owner.connect(20s) && owner.claim_and_activate();
    const char byte = ok ? '1' : '0';
    if (write(ready[1], &byte, 1) != 1) _exit(2);
    pause();
    _exit(0);
  }
  close(ready[1]);
  char byte = 0;
  const ssize_t n = read(ready[0], &byte, 1);
  close(ready[0]);
  if (n != 1 || byte != '1') {
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    FAIL() << "the owner child did not claim and activate";
  }

  TestClient survivor(domain_, kOtherId, "survivor");
  ASSERT_TRUE(survivor.connect(20s));
  const auto refused = survivor.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->last_code, isa_v2_RESULT_REJECTED_NOT_OWNER);

  const std::int64_t killed_ns = monotonic_ns();
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  const auto freed = survivor.wait_status(10s, [](const isa_v2_Status& s) {
    return s.owner_client_id == 0 && s.state == isa_v2_STATE_HOLD;
  });
  ASSERT_TRUE(freed) << "the dead owner's claim was never released";
  const double freed_after_s = static_cast<double>(freed->time_ns - killed_ns) * 1e-9;
  std::printf("lease: actuator freed and held %.2f s after the owner was killed\n", freed_after_s);
  EXPECT_LT(freed_after_s, 3.0);
  const auto granted = survivor.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(granted);
  EXPECT_EQ(granted->owner_client_id, kOtherId) << granted->last_reason;
}

}  // namespace
}  // namespace isa::test
