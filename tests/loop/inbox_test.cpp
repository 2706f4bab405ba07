// Issue 12 item 3: one ordered inbox per actuator. A QUICK_STOP in the middle of a setpoint
// flood is applied in order and in the cycle it is taken; states, motions and tunings are
// never dropped, setpoints only when there is no room, each one counted; a seeded randomised
// run checks the ordering and counting invariants (the seed is printed on failure).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <variant>
#include <vector>

#include "allocation_counter.hpp"
#include "isa/loop/command_sender.hpp"
#include "loop_fixture.hpp"

namespace isa::loop {
namespace {

SetpointCommand now_setpoint(double position_m, std::int64_t arrival_ns) {
  SetpointCommand command;
  command.setpoint.position_m = position_m;  // time_ns 0: one interval after arrival
  command.arrival_ns = arrival_ns;
  return command;
}

TEST(Inbox, AQuickStopInASetpointFloodIsAppliedInOrderInTheCycleItIsTaken) {
  testing::LoopFixture fx;
  fx.activate();
  CommandSender sender(fx.loop().inbox());
  const double start_m = fx.loop().sample().demand.position_m;
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(sender.send_setpoint(now_setpoint(start_m, fx.now_ns())));
  sender.send(ModeCommand{service::State::kStopping, 100, 20.0});
  for (int i = 0; i < 100; ++i)
    ASSERT_TRUE(sender.send_setpoint(now_setpoint(start_m + 0.01, fx.now_ns())));
  const LoopSample& sample = fx.step();
  EXPECT_EQ(sample.state, service::State::kStopping);
  EXPECT_EQ(fx.loop().pipeline().mode(), motion::PipelineMode::kStopping);
  EXPECT_EQ(fx.loop().epoch(), 100u);
  // The 100 before the stop were taken; the 100 after it, refused by the loop and counted.
  EXPECT_EQ(fx.loop().refused_setpoints(), 100u);
  EXPECT_EQ(sender.dropped_setpoints(), 0u);
  EXPECT_TRUE(fx.loop().inbox().empty());
  for (int i = 0; i < 2000 && !fx.loop().at_rest(); ++i) fx.step();
  EXPECT_TRUE(fx.loop().at_rest());
  EXPECT_NEAR(fx.loop().sample().demand.position_m, start_m, 1e-4);  // never went for +10 mm
}

TEST(Inbox, StatesAreNeverDroppedSetpointsAreDroppedOnlyWithoutRoomAndCounted) {
  CommandInbox inbox;
  CommandSender sender(inbox);
  const std::size_t setpoint_room = kInboxCapacity - CommandSender::kSetpointHeadroom;
  std::size_t taken = 0;
  while (sender.send_setpoint(now_setpoint(0.05, static_cast<std::int64_t>(taken)))) ++taken;
  EXPECT_EQ(taken, setpoint_room);
  EXPECT_EQ(sender.dropped_setpoints(), 1u);
  // 100 states: 32 fit, 68 wait in order; a setpoint may not overtake them.
  for (std::uint64_t epoch = 1; epoch <= 100; ++epoch)
    sender.send(ModeCommand{service::State::kHold, epoch, 2.0});
  EXPECT_EQ(sender.waiting(), 68u);
  EXPECT_FALSE(sender.send_setpoint(now_setpoint(0.05, 0)));
  EXPECT_EQ(sender.dropped_setpoints(), 2u);
  std::vector<std::uint64_t> epochs;
  LoopCommand command;
  while (epochs.size() < 100) {
    while (inbox.try_pop(command))
      if (const auto* mode = std::get_if<ModeCommand>(&command)) epochs.push_back(mode->epoch);
    sender.flush();
  }
  for (std::size_t i = 0; i < epochs.size(); ++i) EXPECT_EQ(epochs[i], i + 1);
  EXPECT_EQ(sender.waiting(), 0u);
}

// Random interleavings of sends (states, motions, setpoints) and of the consumer taking a
// random number of commands. Invariants: every state and motion arrives, all in the order
// sent; setpoints arrive in order, none after a command sent later; arrived + dropped
// setpoints = sent; taking commands allocates nothing.
TEST(Inbox, RandomisedOrderingAndCounting) {
  for (const std::uint64_t seed : {1u, 2u, 3u, 17u, 4242u, 99991u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 random(seed);
    CommandInbox inbox;
    CommandSender sender(inbox);
    std::uint64_t next = 1, sent_setpoints = 0, sent_others = 0;
    std::uint64_t last_seen = 0, arrived_setpoints = 0, arrived_others = 0;
    std::int64_t pop_allocations = 0;
    auto take = [&](std::size_t n) {
      const control::testing::AllocationCounter counter;
      LoopCommand command;
      for (std::size_t i = 0; i < n && inbox.try_pop(command); ++i) {
        std::uint64_t order = 0;
        if (const auto* s = std::get_if<SetpointCommand>(&command)) {
          order = static_cast<std::uint64_t>(s->arrival_ns);
          ++arrived_setpoints;
        } else if (const auto* m = std::get_if<ModeCommand>(&command)) {
          order = m->epoch;
          ++arrived_others;
        } else if (const auto* mo = std::get_if<MotionCommand>(&command)) {
          order = mo->tag;
          ++arrived_others;
        }
        ASSERT_GT(order, last_seen);
        last_seen = order;
      }
      pop_allocations += counter.allocations();
    };
    for (int op = 0; op < 20'000; ++op) {
      const auto dice = random() % 100;
      if (dice < 70) {
        ++sent_setpoints;
        sender.send_setpoint(now_setpoint(0.05, static_cast<std::int64_t>(next++)));
      } else if (dice < 80) {
        ++sent_others;
        sender.send(ModeCommand{service::State::kActive, next++, 2.0});
      } else if (dice < 85) {
        ++sent_others;
        sender.send(MotionCommand{motion::MotionSpec{}, next++});
      } else {
        take(random() % 8);  // slower than the producer on average: the inbox fills
        sender.flush();
      }
    }
    while (arrived_others < sent_others || !inbox.empty()) {
      take(kInboxCapacity);
      sender.flush();
    }
    EXPECT_EQ(arrived_others, sent_others);
    EXPECT_EQ(arrived_setpoints + sender.dropped_setpoints(), sent_setpoints);
    EXPECT_GT(sender.dropped_setpoints(), 0u);  // the run did fill the inbox
    EXPECT_EQ(pop_allocations, 0);
  }
}

}  // namespace
}  // namespace isa::loop
