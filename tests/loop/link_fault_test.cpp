// Issue 12 item 2: the loop's link checks, driven by the fault-injecting backend wrapped
// around the simulated plant. N consecutive missed frames (max_missed_frames, 10) latch the
// backend-link fault with the safe state (hold falls back to valve null: the loop has no
// sensors it can trust), N-1 do not; a device status fault trips at once; a corrupted frame
// is a sensor fault; what the loop counted equals what the injector did.
#include <gtest/gtest.h>

#include <vector>

#include "isa/plant/fault_injecting_backend.hpp"
#include "loop_fixture.hpp"

namespace isa::loop {
namespace {

// The loop on the plant through the injector, brought to ACTIVE (100 cycles in each state).
testing::LoopFixture injected(std::vector<plant::ScriptedFault> script,
                              const plant::FaultInjectingBackend::Params& random = {}) {
  return testing::LoopFixture({}, {}, 0, true, testing::Injection{std::move(script), random});
}

plant::ScriptedFault scripted(plant::InjectedFault kind, std::uint64_t first, std::uint64_t n) {
  plant::ScriptedFault fault;
  fault.kind = kind;
  fault.first_cycle = first;
  fault.cycles = n;
  return fault;
}

constexpr std::uint64_t kAt = 1000;  // well into ACTIVE (300 cycles of set-up)

TEST(LinkFault, NineMissedFramesAreCountedTenLatchTheBackendLinkFaultWithTheSafeState) {
  for (const std::uint64_t missed : {9u, 10u}) {
    SCOPED_TRACE("missed " + std::to_string(missed));
    testing::LoopFixture fx = injected({scripted(plant::InjectedFault::kDrop, kAt, missed)});
    fx.activate(0.01);
    fx.run_cycles(1100);
    const bool faulted = missed >= 10;
    EXPECT_EQ(fx.loop().fault_latched(), faulted);
    EXPECT_EQ(fx.loop().link().counts().stale, missed);
    EXPECT_EQ(fx.loop().link().counts().frames_lost, missed);
    if (faulted) {
      EXPECT_EQ(fx.loop().latched_faults(), service::bit(service::Fault::kBackendLink));
      EXPECT_EQ(fx.loop().fault_reason(),
                "backend link: no fresh frame for 10 frame periods of 100 us (limit 10)");
      EXPECT_EQ(fx.loop().sample().spool_command_m, 0.0);  // hold -> null: no sensors to trust
    } else {
      EXPECT_EQ(fx.loop().latched_faults(), 0u);
      EXPECT_EQ(fx.loop().sample().state, service::State::kActive);
    }
  }
}

TEST(LinkFault, ADeviceStatusFaultTripsAtOnce) {
  testing::LoopFixture fx = injected({scripted(plant::InjectedFault::kDeviceFault, kAt, 1)});
  fx.activate(0.01);
  fx.run_cycles(int{kAt} - 300);  // up to the read before it
  EXPECT_FALSE(fx.loop().fault_latched());
  fx.run_cycles(1);
  EXPECT_TRUE(fx.loop().fault_latched());
  EXPECT_EQ(fx.loop().latched_faults(), service::bit(service::Fault::kBackendLink));
  EXPECT_EQ(fx.loop().sample().spool_command_m, 0.0);
}

TEST(LinkFault, ANonFiniteChannelIsThatSensorsFault) {
  testing::LoopFixture fx = injected({scripted(plant::InjectedFault::kCorruptNonFinite, kAt, 1)});
  fx.activate(0.01);
  fx.run_cycles(1000);
  EXPECT_EQ(fx.loop().latched_faults() & service::bit(service::Fault::kPositionSensor),
            service::bit(service::Fault::kPositionSensor));
  EXPECT_EQ(fx.loop().latched_faults() & service::bit(service::Fault::kBackendLink), 0u);
}

// A backend that was never activated gives no frames: the link check faults after the limit,
// with the valve at null, as for a link that never came up.
TEST(LinkFault, ABackendNeverActivatedIsALinkFault) {
  testing::LoopFixture fx({}, {}, 0, false);
  fx.mode(service::State::kDisabled);
  for (int i = 0; i < 9; ++i) fx.step();
  EXPECT_EQ(fx.loop().sample().active_faults, 0u);
  fx.step();
  EXPECT_EQ(fx.loop().sample().active_faults, service::bit(service::Fault::kBackendLink));
  EXPECT_EQ(fx.loop().sample().read_status, plant::ReadStatus::kLost);
  EXPECT_EQ(fx.loop().sample().spool_command_m, 0.0);
}

// A seeded random schedule of short drops and delays (too short to fault): the loop's counts
// equal the injector's.
TEST(LinkFault, TheLoopCountsWhatTheInjectorDid) {
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    plant::FaultInjectingBackend::Params random;
    random.seed = seed;
    random.drop_rate = 0.01;
    random.delay_rate = 0.002;
    random.delay_cycles = 3;
    random.delay_duration_cycles = 5;
    testing::LoopFixture fx = injected({}, random);
    fx.activate(0.01);
    fx.run_cycles(20'000);
    const plant::InjectionCounts& injected = fx.injector().counts();
    EXPECT_GT(injected.dropped, 0u);
    EXPECT_EQ(fx.loop().link().counts().stale, injected.stale);
    EXPECT_FALSE(fx.loop().fault_latched());
  }
}

}  // namespace
}  // namespace isa::loop
