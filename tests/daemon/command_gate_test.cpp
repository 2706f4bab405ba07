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

}  // namespace
}  // namespace isa::daemon
