// Issue 10 item 2: a stall of the service process (SIGSTOP, then SIGCONT) on the simulated
// plant is counted and published (LoopStatistics.stalls, longest_stall_ns), and is no fault:
// the sensor checks judge the backend's frames, not the wall time the loop lost. Before the
// fix each of these faulted "position sensor stale: no new encoder sample for ... ms".
#include <signal.h>

#include <cstdio>
#include <thread>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0xabcd'0201;

class ServiceStall : public ServiceProcess {
 protected:
  // Stops the service for `stall`, lets it run on, and checks the Status after it.
  void stall_and_check(TestClient& client, std::chrono::milliseconds stall,
                       isa_v2_ActuatorState expected_state) {
    const auto before = client.wait_status(5s, [](const isa_v2_Status&) { return true; });
    ASSERT_TRUE(before);
    ASSERT_EQ(kill(pid_, SIGSTOP), 0);
    std::this_thread::sleep_for(stall);
    ASSERT_EQ(kill(pid_, SIGCONT), 0);
    // Two periodic Status later (2 Hz): whatever the stall caused has been published.
    std::optional<isa_v2_Status> after;
    const std::int64_t resumed_ns = monotonic_ns();
    after = client.wait_status(5s, [&](const isa_v2_Status& s) {
      return s.time_ns > resumed_ns + 600'000'000 && s.loop.stalls > before->loop.stalls;
    });
    ASSERT_TRUE(after) << "no Status counting the stall";
    EXPECT_EQ(after->state, expected_state) << after->transition_reason;
    EXPECT_EQ(after->latched_faults, 0u) << after->transition_reason;
    EXPECT_EQ(after->active_faults, 0u);
    const auto stall_ns = std::chrono::nanoseconds(stall).count();
    // SIGSTOP takes effect at once, SIGCONT after the sleep: the loop lost about the stall.
    EXPECT_GE(after->loop.longest_stall_ns, stall_ns * 8 / 10);
    EXPECT_GE(after->loop.wakeup_latency_max_all_time_ns, after->loop.longest_stall_ns);
    std::printf(
        "stall %lld ms: stalls %llu, longest %.1f ms, state %d, faults %u\n",
        static_cast<long long>(stall.count()), static_cast<unsigned long long>(after->loop.stalls),
        after->loop.longest_stall_ns * 1e-6, static_cast<int>(after->state), after->latched_faults);
  }

  void enable(TestClient& client) {
    ASSERT_TRUE(client.ownership(isa_v2_OWNERSHIP_CLAIM));
    const auto r = client.command(isa_v2_STATE_COMMAND_ENABLE);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->code, isa_v2_RESULT_ACCEPTED) << r->reason;
  }
};

TEST_F(ServiceStall, StallOf40msWithCatchUpInHoldIsCountedNotAFault) {
  start_service();
  TestClient client(domain_, kClientId, "stall-test");
  ASSERT_TRUE(client.connect(20s));
  enable(client);
  stall_and_check(client, 40ms, isa_v2_STATE_HOLD);
}

TEST_F(ServiceStall, StallOf8msWithSkipInHoldIsCountedNotAFault) {
  edit_config("late_policy: catch_up", "late_policy: skip");
  start_service();
  TestClient client(domain_, kClientId, "stall-test");
  ASSERT_TRUE(client.connect(20s));
  enable(client);
  stall_and_check(client, 8ms, isa_v2_STATE_HOLD);
}

TEST_F(ServiceStall, StallOf30msWhileDisabledIsCountedNotAFault) {
  start_service();
  TestClient client(domain_, kClientId, "stall-test");
  ASSERT_TRUE(client.connect(20s));
  stall_and_check(client, 30ms, isa_v2_STATE_DISABLED);
}

}  // namespace
}  // namespace isa::test
