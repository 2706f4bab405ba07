// The text helpers: every enumerator has its own name, names read back, and values outside an
// enumeration (possible from the network) are shown, not mistaken for one.
#include "isa/client/text.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

using isa::client::to_text;

TEST(ClientText, EveryResultCodeHasItsOwnName) {
  std::set<std::string> names;
  for (int c = isa_v2_RESULT_ACCEPTED; c <= isa_v2_RESULT_REJECTED_CONFLICT; ++c)
    names.insert(to_text(static_cast<isa_v2_ResultCode>(c)));
  EXPECT_EQ(names.size(), 10u);
  EXPECT_EQ(to_text(isa_v2_RESULT_REJECTED_NOT_OWNER), "rejected_not_owner");
  EXPECT_EQ(to_text(isa_v2_RESULT_ABORTED), "aborted");
  EXPECT_EQ(to_text(isa_v2_RESULT_REJECTED_CONFLICT), "rejected_conflict");
  EXPECT_EQ(to_text(static_cast<isa_v2_ResultCode>(10)), "unknown(10)");
}

TEST(ClientText, StatesAndOutOfRangeValues) {
  EXPECT_EQ(to_text(isa_v2_STATE_INIT), "init");
  EXPECT_EQ(to_text(isa_v2_STATE_ACTIVE), "active");
  EXPECT_EQ(to_text(isa_v2_STATE_FAULT), "fault");
  EXPECT_EQ(to_text(static_cast<isa_v2_ActuatorState>(-1)), "unknown(-1)");
  EXPECT_EQ(to_text(static_cast<isa_v2_ActuatorState>(6)), "unknown(6)");
}

TEST(ClientText, StateCommandsReadBack) {
  for (int c = isa_v2_STATE_COMMAND_ENABLE; c <= isa_v2_STATE_COMMAND_RESET; ++c) {
    const auto command = static_cast<isa_v2_StateCommandKind>(c);
    EXPECT_EQ(isa::client::parse_state_command(to_text(command)), command) << to_text(command);
  }
  EXPECT_EQ(to_text(isa_v2_STATE_COMMAND_QUICK_STOP), "quick-stop");
  EXPECT_FALSE(isa::client::parse_state_command("Enable").has_value());
  EXPECT_FALSE(isa::client::parse_state_command("").has_value());
}

TEST(ClientText, TuningNamesReadBack) {
  EXPECT_EQ(isa::client::parse_controller_kind("linear"), isa_v2_CONTROLLER_LINEAR);
  EXPECT_EQ(isa::client::parse_controller_kind(to_text(isa_v2_CONTROLLER_SLIDING_MODE)),
            isa_v2_CONTROLLER_SLIDING_MODE);
  EXPECT_EQ(isa::client::parse_demand_source(to_text(isa_v2_DEMAND_CONSTRAINED_TRAJECTORY)),
            isa_v2_DEMAND_CONSTRAINED_TRAJECTORY);
  EXPECT_FALSE(isa::client::parse_demand_source("trajectory").has_value());
}

TEST(ClientText, FaultBits) {
  EXPECT_EQ(isa::client::fault_text(0), "none");
  EXPECT_EQ(isa::client::fault_text(isa_v2_FAULT_FOLLOWING_ERROR | isa_v2_FAULT_RT_OVERRUN),
            "following_error|rt_overrun");
  EXPECT_EQ(isa::client::fault_text(isa_v2_FAULT_SPOOL_SENSOR | 0x10000u), "spool_sensor|0x10000");
  EXPECT_EQ(isa::client::fault_text(isa_v2_FAULT_SUSTAINED_OSCILLATION), "sustained_oscillation");
}

TEST(ClientText, BoundedStringsAreCutAtTheirEnd) {
  const char terminated[8] = "abc";
  const char full[4] = {'w', 'x', 'y', 'z'};  // no terminator: the field's size bounds it
  EXPECT_EQ(isa::client::text_of(terminated), "abc");
  EXPECT_EQ(isa::client::text_of(full), "wxyz");
}

}  // namespace
