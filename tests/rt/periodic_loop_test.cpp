#include "isa/rt/periodic_loop.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>

#include "allocation_counter.hpp"

namespace isa::rt {
namespace {

using control::testing::allocation_count;

constexpr std::int64_t kMs = 1'000'000;

LoopConfig quiet_config(std::int64_t period_ns) {
  LoopConfig config;
  config.period_ns = period_ns;
  config.use_fifo = false;
  config.lock_memory = false;
  return config;
}

// --- CycleScheduler: the policy on synthetic times (deterministic) ---

TEST(CycleScheduler, OnTimeWakeupsRunOneSlotEach) {
  CycleScheduler s(1000 * kMs, kMs, LatePolicy::kSkip, 3);
  for (std::uint64_t k = 0; k < 5; ++k) {
    EXPECT_EQ(s.next_due_ns(), 1000 * kMs + static_cast<std::int64_t>(k) * kMs);
    const auto plan = s.on_wakeup(s.next_due_ns() + 50'000);
    EXPECT_EQ(plan.first_slot, k);
    EXPECT_EQ(plan.first_periods, 1u);
    EXPECT_EQ(plan.calls, 1u);
    EXPECT_EQ(plan.skipped, 0u);
    EXPECT_EQ(plan.latency_ns, 50'000);
    EXPECT_FALSE(plan.late);
  }
}

TEST(CycleScheduler, SkipRunsTheNewestSlotWithThePeriodsElapsed) {
  CycleScheduler s(0, kMs, LatePolicy::kSkip, 3);
  s.on_wakeup(0);  // slot 0
  // Slot 1 is due at 1 ms; woken at 6.2 ms: slots 2..6 are due too.
  const auto plan = s.on_wakeup(6 * kMs + 200'000);
  EXPECT_TRUE(plan.late);
  EXPECT_EQ(plan.latency_ns, 5 * kMs + 200'000);
  EXPECT_EQ(plan.first_slot, 6u);
  EXPECT_EQ(plan.first_periods, 6u);  // from slot 0 to slot 6
  EXPECT_EQ(plan.calls, 1u);
  EXPECT_EQ(plan.skipped, 5u);
  EXPECT_EQ(s.next_slot(), 7u);
  EXPECT_EQ(s.next_due_ns(), 7 * kMs);  // time base kept
}

TEST(CycleScheduler, CatchUpRunsMissedSlotsUpToTheBound) {
  CycleScheduler s(0, kMs, LatePolicy::kCatchUp, 3);
  s.on_wakeup(0);
  // Two slots missed (within the bound of 3): slots 1, 2, 3 back-to-back.
  auto plan = s.on_wakeup(3 * kMs + 10);
  EXPECT_TRUE(plan.late);
  EXPECT_EQ(plan.first_slot, 1u);
  EXPECT_EQ(plan.first_periods, 1u);
  EXPECT_EQ(plan.calls, 3u);
  EXPECT_EQ(plan.skipped, 0u);
  // Due slot 4; woken at 10 ms: slots 5..10 missed (6 > 3): skip 4..6, run 7..10.
  plan = s.on_wakeup(10 * kMs);
  EXPECT_EQ(plan.skipped, 3u);
  EXPECT_EQ(plan.first_slot, 7u);
  EXPECT_EQ(plan.first_periods, 4u);  // slot 3 -> slot 7
  EXPECT_EQ(plan.calls, 4u);          // 7, 8, 9, 10
  EXPECT_EQ(s.next_slot(), 11u);
}

TEST(CycleScheduler, PeriodsAlwaysSumToTheTimeBase) {
  for (LatePolicy policy : {LatePolicy::kSkip, LatePolicy::kCatchUp}) {
    CycleScheduler s(0, 100'000, policy, 2);
    std::uint64_t periods = 0;
    std::uint64_t last_slot = 0;
    std::int64_t now = 0;
    for (int i = 0; i < 1000; ++i) {
      // Wake-ups from on time to 7 periods late, deterministic pattern.
      now = std::max(now, s.next_due_ns()) + (i % 13 == 0 ? 700'000 : (i * 7919) % 90'000);
      const auto plan = s.on_wakeup(now);
      periods += plan.first_periods + (plan.calls - 1);
      last_slot = plan.first_slot + plan.calls - 1;
    }
    EXPECT_EQ(periods, last_slot + 1);
    EXPECT_EQ(s.next_slot(), last_slot + 1);
  }
}

// --- PeriodicLoop on the real clock (counts, not timing) ---

TEST(PeriodicLoop, RejectsAnInvalidConfig) {
  LoopConfig config = quiet_config(10);
  EXPECT_THROW(PeriodicLoop(config, [](const CycleInfo&) {}), std::invalid_argument);
  EXPECT_NE(config.validate().find("period_ns = 10"), std::string::npos);
}

TEST(PeriodicLoop, RunsAbout200CyclesIn200msAt1kHzWithoutAllocating) {
  std::atomic<std::uint64_t> calls{0};
  std::atomic<std::int64_t> allocations_at_10{-1};
  std::atomic<std::int64_t> allocations_at_150{-1};
  PeriodicLoop loop(quiet_config(kMs), [&](const CycleInfo&) {
    const std::uint64_t n = calls.fetch_add(1) + 1;
    if (n == 10) allocations_at_10 = allocation_count();
    if (n == 150) allocations_at_150 = allocation_count();
  });
  const auto status = loop.start();
  EXPECT_TRUE(status.started);
  EXPECT_FALSE(status.fifo);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  loop.stop();
  EXPECT_FALSE(loop.running());

  const LoopStats stats = loop.stats();
  EXPECT_GE(calls.load(), 150u);
  EXPECT_LE(calls.load(), 210u);
  EXPECT_EQ(stats.calls, calls.load());
  EXPECT_EQ(stats.latency.count(), stats.wakeups);
  EXPECT_GE(stats.max_latency_ns, stats.latency.percentile(0.5));
  // Nothing allocated on any thread while the loop ran (the test thread only sleeps).
  ASSERT_GE(allocations_at_150.load(), 0);
  EXPECT_EQ(allocations_at_150.load(), allocations_at_10.load());
}

TEST(PeriodicLoop, StopBeforeStartAndTwiceIsHarmless) {
  PeriodicLoop loop(quiet_config(kMs), [](const CycleInfo&) {});
  loop.stop();
  EXPECT_FALSE(loop.running());
  loop.stop();
}

TEST(PeriodicLoop, ReportsRefusedRealTimeSettingsAndRunsAnyway) {
  LoopConfig config = quiet_config(kMs);
  config.use_fifo = true;
  config.fifo_priority = 1000;  // outside SCHED_FIFO's range on any Linux
  std::atomic<int> calls{0};
  PeriodicLoop loop(config, [&](const CycleInfo&) { ++calls; });
  const auto status = loop.start();
  EXPECT_TRUE(status.started);
  EXPECT_FALSE(status.fifo);
  EXPECT_NE(status.message.find("SCHED_FIFO 1000"), std::string::npos) << status.message;
  while (calls.load() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();
}

// The highest-numbered CPU this process may run on. A container's or a CI runner's cpuset
// need not contain CPU 0, and pinning outside the allowed set fails with EINVAL; taking the
// last allowed one also differs from CPU 0 wherever more than one CPU is allowed.
int last_allowed_cpu() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) return -1;
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu) {
    if (CPU_ISSET(cpu, &allowed)) return cpu;
  }
  return -1;
}

// rt.cpu: the loop's thread runs on the CPU asked for; a CPU that does not exist is reported
// and the loop runs anyway.
TEST(PeriodicLoop, PinsItsThreadToTheConfiguredCpu) {
  const int cpu = last_allowed_cpu();
  ASSERT_GE(cpu, 0) << "sched_getaffinity gave no CPU";
  LoopConfig config = quiet_config(kMs);
  config.cpu = cpu;
  std::atomic<int> cpu_seen{-1};
  PeriodicLoop pinned(config, [&](const CycleInfo&) { cpu_seen = sched_getcpu(); });
  const auto status = pinned.start();
  EXPECT_TRUE(status.pinned) << status.message;
  while (cpu_seen.load() < 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  pinned.stop();
  EXPECT_EQ(cpu_seen.load(), cpu);

  config.cpu = CPU_SETSIZE + 1;
  std::atomic<int> calls{0};
  PeriodicLoop refused(config, [&](const CycleInfo&) { ++calls; });
  const auto refusal = refused.start();
  EXPECT_FALSE(refusal.pinned);
  EXPECT_NE(refusal.message.find("CPU"), std::string::npos) << refusal.message;
  while (calls.load() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  refused.stop();
}

// A callback that sleeps 5 periods once makes the next wake-up late by about 4 periods.
TEST(PeriodicLoop, SkipPolicyPassesThePeriodsElapsed) {
  constexpr int kStallAt = 5;
  std::atomic<std::uint32_t> max_periods{0};
  std::atomic<std::uint64_t> periods_sum{0};
  std::atomic<std::uint64_t> last_cycle{0};
  std::atomic<int> calls{0};
  PeriodicLoop loop(quiet_config(kMs), [&](const CycleInfo& info) {
    periods_sum += info.periods;
    last_cycle = info.cycle;
    if (info.periods > max_periods) max_periods = info.periods;
    if (calls.fetch_add(1) + 1 == kStallAt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  loop.start();
  while (calls.load() < kStallAt + 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();
  const LoopStats stats = loop.stats();
  EXPECT_GE(max_periods.load(), 5u);
  EXPECT_GE(stats.late_wakeups, 1u);
  EXPECT_GE(stats.skipped_slots, 4u);
  EXPECT_EQ(stats.catch_up_calls, 0u);
  EXPECT_EQ(periods_sum.load(), last_cycle.load() + 1);  // plant time == time base
  EXPECT_GE(stats.max_execution_ns, 5 * kMs);
}

TEST(PeriodicLoop, CatchUpPolicyRunsBoundedBackToBackCalls) {
  constexpr int kStallAt = 5;
  LoopConfig config = quiet_config(kMs);
  config.late_policy = LatePolicy::kCatchUp;
  config.max_catch_up_cycles = 2;
  std::atomic<std::uint64_t> catch_up_calls{0};
  std::atomic<std::uint64_t> periods_sum{0};
  std::atomic<std::uint64_t> last_cycle{0};
  std::atomic<int> calls{0};
  PeriodicLoop loop(config, [&](const CycleInfo& info) {
    periods_sum += info.periods;
    last_cycle = info.cycle;
    if (info.catch_up) ++catch_up_calls;
    if (calls.fetch_add(1) + 1 == kStallAt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  loop.start();
  while (calls.load() < kStallAt + 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();
  const LoopStats stats = loop.stats();
  // About 4 slots missed after the stall: 2 run back-to-back, the older ones skipped.
  EXPECT_GE(catch_up_calls.load(), 2u);
  EXPECT_EQ(stats.catch_up_calls, catch_up_calls.load());
  EXPECT_GE(stats.skipped_slots, 1u);
  EXPECT_EQ(periods_sum.load(), last_cycle.load() + 1);
}

// A callback that sleeps 6 periods once: the next wake-up is a stall (threshold 3 periods),
// counted with its length, and its calls carry the latency.
TEST(PeriodicLoop, CountsAStallAndPassesItsLatency) {
  constexpr int kStallAt = 5;
  LoopConfig config = quiet_config(kMs);
  config.stall_threshold_ns = 3 * kMs;
  std::atomic<std::int64_t> max_latency_seen{0};
  std::atomic<int> calls{0};
  PeriodicLoop loop(config, [&](const CycleInfo& info) {
    if (info.latency_ns > max_latency_seen) max_latency_seen = info.latency_ns;
    if (calls.fetch_add(1) + 1 == kStallAt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(6));
    }
  });
  loop.start();
  while (calls.load() < kStallAt + 10) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop.stop();
  const LoopStats stats = loop.stats();
  EXPECT_GE(stats.stalls, 1u);
  EXPECT_GE(stats.longest_stall_ns, 4 * kMs);
  EXPECT_EQ(stats.longest_stall_ns, stats.max_latency_ns);
  EXPECT_EQ(max_latency_seen.load(), stats.max_latency_ns);
}

TEST(PeriodicLoop, RejectsANonPositiveStallThreshold) {
  LoopConfig config;
  config.stall_threshold_ns = 0;
  EXPECT_NE(config.validate().find("stall_threshold_ns = 0"), std::string::npos);
}

}  // namespace
}  // namespace isa::rt
