// Command rights: claim, refusal naming the owner, release, loss of the claim instance,
// and request-id freshness per topic for the owner only.
#include "command_gate.hpp"

#include <gtest/gtest.h>

namespace isa::daemon {
namespace {

constexpr std::uint64_t kAlice = 11, kBob = 22;
constexpr std::uint64_t kAliceInstance = 1001, kBobInstance = 1002;

TEST(CommandGate, OneOwnerAtATimeAndTheOthersAreToldWho) {
  CommandGate gate;
  EXPECT_EQ(gate.admit(kAlice, RequestTopic::kState, 1).code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_TRUE(gate.claim(kAlice, "alice@host", kAliceInstance).accepted());
  EXPECT_TRUE(gate.claim(kAlice, "alice@host", kAliceInstance).accepted());  // idempotent
  const Verdict refused = gate.claim(kBob, "bob", kBobInstance);
  EXPECT_EQ(refused.code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_NE(refused.reason.find("alice@host"), std::string::npos) << refused.reason;
  EXPECT_EQ(gate.owner(), kAlice);
  EXPECT_EQ(gate.admit(kBob, RequestTopic::kState, 1).code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_EQ(gate.release(kBob).code, isa_v2_RESULT_REJECTED_NOT_OWNER);
  EXPECT_TRUE(gate.release(kAlice).accepted());
  EXPECT_EQ(gate.owner(), 0u);
  EXPECT_TRUE(gate.claim(kBob, "bob", kBobInstance).accepted());
  EXPECT_EQ(gate.claim(0, "nobody", 7).code, isa_v2_RESULT_REJECTED_INVALID);
}

TEST(CommandGate, LosingTheOwnersInstanceFreesIt) {
  CommandGate gate;
  ASSERT_TRUE(gate.claim(kAlice, "alice", kAliceInstance).accepted());
  EXPECT_FALSE(gate.instance_lost(kBobInstance));  // someone else's instance
  EXPECT_EQ(gate.owner(), kAlice);
  EXPECT_TRUE(gate.instance_lost(kAliceInstance));
  EXPECT_EQ(gate.owner(), 0u);
  EXPECT_FALSE(gate.instance_lost(kAliceInstance));
}

TEST(CommandGate, RequestIdsMustIncreasePerTopicAndStartAfreshForANewOwner) {
  CommandGate gate;
  ASSERT_TRUE(gate.claim(kAlice, "alice", kAliceInstance).accepted());
  EXPECT_TRUE(gate.admit(kAlice, RequestTopic::kState, 5).accepted());
  const Verdict repeated = gate.admit(kAlice, RequestTopic::kState, 5);
  EXPECT_EQ(repeated.code, isa_v2_RESULT_REJECTED_DUPLICATE);
  EXPECT_NE(repeated.reason.find("request_id = 5"), std::string::npos) << repeated.reason;
  EXPECT_EQ(gate.admit(kAlice, RequestTopic::kState, 4).code, isa_v2_RESULT_REJECTED_DUPLICATE);
  EXPECT_TRUE(gate.admit(kAlice, RequestTopic::kMotion, 5).accepted());  // its own sequence
  EXPECT_TRUE(gate.admit(kAlice, RequestTopic::kState, 6).accepted());
  ASSERT_TRUE(gate.release(kAlice).accepted());
  ASSERT_TRUE(gate.claim(kBob, "bob", kBobInstance).accepted());
  EXPECT_TRUE(gate.admit(kBob, RequestTopic::kState, 1).accepted());
}

// An id conflict suspends every right: claims and requests (even the owner's) are refused
// naming the other service; release still works; the owner is kept; it all resumes after.
TEST(CommandGate, AnIdConflictRefusesClaimsAndRequestsUntilItEnds) {
  CommandGate gate;
  ASSERT_TRUE(gate.claim(kAlice, "alice", kAliceInstance).accepted());
  gate.set_conflict("isa-service pid 42 on host h", 7);
  EXPECT_EQ(gate.conflict(), "isa-service pid 42 on host h");
  const Verdict request = gate.admit(kAlice, RequestTopic::kMotion, 1);
  EXPECT_EQ(request.code, isa_v2_RESULT_REJECTED_CONFLICT);
  EXPECT_NE(request.reason.find("pid 42 on host h"), std::string::npos) << request.reason;
  EXPECT_EQ(gate.claim(kBob, "bob", kBobInstance).code, isa_v2_RESULT_REJECTED_CONFLICT);
  EXPECT_EQ(gate.owner(), kAlice);
  gate.set_conflict(std::nullopt, 7);
  EXPECT_TRUE(gate.conflict().empty());
  EXPECT_TRUE(gate.admit(kAlice, RequestTopic::kMotion, 1).accepted());
  gate.set_conflict("other", 7);
  EXPECT_TRUE(gate.release(kAlice).accepted());
  EXPECT_EQ(gate.owner(), 0u);
}

}  // namespace
}  // namespace isa::daemon
