// The setpoint watchdog, timed from the service's own transition timestamps: once the
// stream stops, ACTIVE -> STOPPING comes after setpoint_timeout_s, and no later than the
// timeout plus the stated slack; then STOPPING -> HOLD.
#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0xabcd'0001;
constexpr double kTimeout_s = 0.05;
// Slack: the service checks the watchdog on every pass of its command loop, which wakes at
// least every 5 ms; plus loopback delivery of the last setpoint (sub-ms) and scheduling on a
// loaded 2-core machine. Stated: 25 ms.
constexpr std::int64_t kSlack_ns = 25'000'000;

TEST_F(ServiceProcess, SetpointStreamStopGoesStoppingThenHoldWithinTheTimeout) {
  start_service();
  TestClient client(domain_, kClientId, "watchdog-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  const std::optional<isa_v2_Telemetry> t = client.next_telemetry(10s);
  ASSERT_TRUE(t);

  // Stream at ~500 Hz for 0.3 s: the watchdog must not fire while the stream runs.
  std::int64_t last_sent_ns = 0;
  const auto until = Clock::now() + 300ms;
  while (Clock::now() < until) {
    last_sent_ns = monotonic_ns();
    client.send_setpoint(t->piston_position_m + 0.001);
    std::this_thread::sleep_for(2ms);
  }
  const auto stopping = client.wait_status(
      5s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_STOPPING; });
  ASSERT_TRUE(stopping) << "no STOPPING after the stream stopped";
  EXPECT_EQ(stopping->previous_state, isa_v2_STATE_ACTIVE);
  EXPECT_STREQ(stopping->transition_reason, "setpoint stream timed out: decelerating to rest");
  const std::int64_t after_ns = stopping->transition_time_ns - last_sent_ns;
  const auto timeout_ns = static_cast<std::int64_t>(kTimeout_s * 1e9);
  EXPECT_GE(after_ns, timeout_ns) << "fired " << after_ns * 1e-6 << " ms after the last setpoint";
  EXPECT_LE(after_ns, timeout_ns + kSlack_ns)
      << "fired " << after_ns * 1e-6 << " ms after the last setpoint";
  std::printf("watchdog: STOPPING %.2f ms after the last setpoint (timeout %.0f ms)\n",
              after_ns * 1e-6, kTimeout_s * 1e3);

  const auto hold =
      client.wait_status(5s, [](const isa_v2_Status& s) { return s.state == isa_v2_STATE_HOLD; });
  ASSERT_TRUE(hold) << "no HOLD after STOPPING";
  EXPECT_EQ(hold->previous_state, isa_v2_STATE_STOPPING);
}

}  // namespace
}  // namespace isa::test
