// Issue 10 item 2 on the closed loop: a loop stall beyond max_stall_ns (rt.max_stall_s, set
// for a device backend) is an rt_overrun with its reason; with max_stall_ns 0 (the simulated
// plant, which waits for the loop) a stall is no fault.
#include <gtest/gtest.h>

#include "loop_fixture.hpp"

namespace isa::loop {
namespace {

class StallFault : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(StallFault, AStallBeyondTheLimitIsAnOverrunOnlyWhereTheDeviceDoesNotWait) {
  const std::int64_t max_stall_ns = GetParam();
  testing::LoopFixture fx({}, {}, max_stall_ns);
  fx.mode(service::State::kDisabled);
  for (int i = 0; i < 10; ++i) fx.step();
  fx.step(9'000'000);
  EXPECT_EQ(fx.loop().latched_faults(), 0u);
  fx.step(30'000'000);
  if (max_stall_ns > 0) {
    EXPECT_EQ(fx.loop().latched_faults(), service::bit(service::Fault::kRtOverrun));
    EXPECT_EQ(fx.loop().fault_reason(),
              "loop stalled 30 ms > rt.max_stall_s 10 ms (a device does not wait)");
  } else {
    EXPECT_EQ(fx.loop().latched_faults(), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, StallFault, ::testing::Values(0, 10'000'000));

}  // namespace
}  // namespace isa::loop
