#include "isa/rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

namespace isa::rt {
namespace {

TEST(SpscRing, EmptyPopFails) {
  SpscRing<int, 4> ring;
  int value = 7;
  EXPECT_TRUE(ring.empty());
  EXPECT_FALSE(ring.try_pop(value));
  EXPECT_EQ(value, 7);
}

TEST(SpscRing, FullPushFailsAndKeepsContents) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_FALSE(ring.try_push(99));
  for (int i = 0; i < 4; ++i) {
    int value = -1;
    ASSERT_TRUE(ring.try_pop(value));
    EXPECT_EQ(value, i);
  }
  EXPECT_TRUE(ring.empty());
}

TEST(SpscRing, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint64_t, 8> ring;
  std::uint64_t next_in = 0;
  std::uint64_t next_out = 0;
  // Alternate bursts of 5 pushes and 5 pops: indices wrap every 8 items.
  for (int round = 0; round < 1000; ++round) {
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(ring.try_push(next_in++));
    for (int i = 0; i < 5; ++i) {
      std::uint64_t value = 0;
      ASSERT_TRUE(ring.try_pop(value));
      ASSERT_EQ(value, next_out++);
    }
  }
  EXPECT_TRUE(ring.empty());
}

// The producer never waits: a full ring drops and counts. The consumer sees every pushed item
// exactly once, in order.
TEST(SpscRing, TwoThreadStressPreservesOrderAndCountsDrops) {
  constexpr std::uint64_t kItems = 1'000'000;
  SpscRing<std::uint64_t, 1024> ring;
  std::uint64_t pushed = 0;
  std::uint64_t dropped = 0;
  std::uint64_t popped = 0;
  bool in_order = true;
  std::atomic<bool> producer_done{false};

  std::thread consumer([&] {
    std::uint64_t last = 0;
    bool first = true;
    for (;;) {
      std::uint64_t value = 0;
      if (ring.try_pop(value)) {
        if (!first && value <= last) in_order = false;
        first = false;
        last = value;
        ++popped;
      } else if (producer_done.load(std::memory_order_acquire)) {
        if (!ring.try_pop(value)) break;
        if (!first && value <= last) in_order = false;
        first = false;
        last = value;
        ++popped;
      }
    }
  });
  for (std::uint64_t i = 0; i < kItems; ++i) {
    if (ring.try_push(i)) {
      ++pushed;
    } else {
      ++dropped;
    }
  }
  producer_done.store(true, std::memory_order_release);
  consumer.join();

  EXPECT_EQ(pushed + dropped, kItems);
  EXPECT_EQ(popped, pushed);
  EXPECT_TRUE(in_order);
  EXPECT_TRUE(ring.empty());
}

}  // namespace
}  // namespace isa::rt
