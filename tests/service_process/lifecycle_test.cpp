// The real isa-service on a private loopback domain: --check-config's exit codes; claim ->
// enable -> activate -> a setpoint 2 mm away reached in telemetry -> HOLD through STOPPING;
// SIGTERM while moving: decelerate, DISABLED, exit 0.
#include <signal.h>
#include <string.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <regex>

#include "service_fixture.hpp"

namespace isa::test {
namespace {

constexpr std::uint64_t kClientId = 0x1234'5678;

TEST_F(ServiceProcess, CheckConfigExitCodes) {
  pid_ = spawn({ISA_SERVICE_EXE, "--check-config", "--config", config_path_});
  ASSERT_GT(pid_, 0);
  std::optional<int> status = wait_exit(pid_, 20s);
  ASSERT_TRUE(status.has_value());
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);

  const std::string bad = config_path_ + ".bad.yaml";
  std::ofstream(bad) << std::regex_replace(read_text_file(config_path_),
                                           std::regex("eta_m_s3: 500.0"), "eta_m_s3: -1.0");
  pid_ = spawn({ISA_SERVICE_EXE, "--check-config", "--config", bad});
  ASSERT_GT(pid_, 0);
  status = wait_exit(pid_, 20s);
  std::remove(bad.c_str());
  ASSERT_TRUE(status.has_value());
  pid_ = -1;
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 2);
}

TEST_F(ServiceProcess, ClaimEnableActivateTrackSetpointAndStop) {
  // This test streams setpoints only while it waits for the target: a long watchdog.
  edit_config("setpoint_timeout_s: 0.05", "setpoint_timeout_s: 2.0");
  start_service();
  TestClient client(domain_, kClientId, "lifecycle-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.wait_status(20s, [](const isa_v2_Status& s) {
    return s.state == isa_v2_STATE_DISABLED;
  })) << "no DISABLED Status from isa-service";
  // The simulated plant's frames, as the loop's link check counted them: all fresh.
  const auto link = client.wait_status(
      5s, [](const isa_v2_Status& s) { return s.backend_link.fresh_frames > 1000; });
  ASSERT_TRUE(link) << "Status.backend_link never counted the backend's frames";
  EXPECT_EQ(link->backend_link.stale_reads, 0u);
  EXPECT_EQ(link->backend_link.frames_lost, 0u);
  EXPECT_EQ(link->backend_link.device_faults, 0u);

  // Without command rights nothing is accepted.
  auto r = client.command(isa_v2_STATE_COMMAND_ENABLE);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_NOT_OWNER) << r->reason;

  const auto claimed = client.ownership(isa_v2_OWNERSHIP_CLAIM);
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->owner_client_id, kClientId) << claimed->last_reason;
  r = client.command(isa_v2_STATE_COMMAND_ACTIVATE);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, isa_v2_RESULT_REJECTED_STATE) << r->reason;  // enable first
  r = client.command(isa_v2_STATE_COMMAND_ENABLE);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->state_after, isa_v2_STATE_HOLD) << r->reason;
  r = client.command(isa_v2_STATE_COMMAND_ACTIVATE);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->state_after, isa_v2_STATE_ACTIVE) << r->reason;

  std::optional<isa_v2_Telemetry> t = client.next_telemetry(10s);
  ASSERT_TRUE(t);
  const double target_m = t->piston_position_m + 0.002;
  // The SMC's boundary layer with friction leaves a steady error of some tens of um (seen:
  // up to 53 um); the demand itself must end on the target.
  constexpr double kTolerance_m = 100e-6;
  constexpr double kDemandTolerance_m = 1e-6;
  int settled = 0;
  const auto deadline = Clock::now() + 10s;
  while (settled < 50 && Clock::now() < deadline) {
    client.send_setpoint(target_m);
    for (int i = 0; i < 10 && settled < 50; ++i) {
      t = client.next_telemetry(100ms);
      if (!t) break;
      const bool there = std::abs(t->piston_position_m - target_m) < kTolerance_m &&
                         std::abs(t->demand_position_m - target_m) < kDemandTolerance_m;
      settled = there ? settled + 1 : 0;
    }
  }
  EXPECT_GE(settled, 50) << "target " << target_m << " m, last telemetry: piston "
                         << (t ? t->piston_position_m : NAN) << " m, demand "
                         << (t ? t->demand_position_m : NAN) << " m";

  r = client.command(isa_v2_STATE_COMMAND_HOLD);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->state_after, isa_v2_STATE_STOPPING) << r->reason;
  EXPECT_TRUE(client.wait_status(10s, [](const isa_v2_Status& s) {
    return s.state == isa_v2_STATE_HOLD && s.previous_state == isa_v2_STATE_STOPPING;
  })) << "no STOPPING -> HOLD";

  const std::optional<int> status = stop_service();
  ASSERT_TRUE(status.has_value()) << "isa-service did not exit after SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);
}

// A stop signal while ACTIVE and moving (SIGTERM, SIGINT, and SIGHUP: a terminal's hang-up
// had killed the service at once, issue 10 item 20): the service decelerates
// (STOPPING -> HOLD), disables and exits 0; the last Status says DISABLED.
class StopSignal : public ServiceProcess, public ::testing::WithParamInterface<int> {};

TEST_P(StopSignal, WhileMovingDeceleratesDisablesPublishesAndExitsZero) {
  edit_config("setpoint_timeout_s: 0.05", "setpoint_timeout_s: 2.0");
  start_service();
  TestClient client(domain_, kClientId, "signal-test");
  ASSERT_TRUE(client.connect(20s));
  ASSERT_TRUE(client.claim_and_activate());
  const std::optional<isa_v2_Telemetry> t = client.next_telemetry(10s);
  ASSERT_TRUE(t);
  client.send_setpoint(t->piston_position_m + 0.02);
  bool moving = false;
  for (int i = 0; i < 200 && !moving; ++i) {
    const auto now = client.next_telemetry(100ms);
    moving = now && std::abs(now->demand_velocity_m_s) > 0.05;
  }
  ASSERT_TRUE(moving) << "the demand never picked up speed";

  const std::optional<int> status = stop_service(GetParam());
  ASSERT_TRUE(status.has_value()) << "isa-service did not exit after " << strsignal(GetParam());
  EXPECT_FALSE(WIFSIGNALED(*status)) << "killed by " << strsignal(WTERMSIG(*status));
  EXPECT_TRUE(WIFEXITED(*status));
  EXPECT_EQ(WEXITSTATUS(*status), 0);
  // Status keeps the last sample per actuator: DISABLED, entered from HOLD (not ACTIVE).
  const auto last = client.wait_status(
      2s, [&](const isa_v2_Status& s) { return s.state == isa_v2_STATE_DISABLED; });
  ASSERT_TRUE(last) << "no DISABLED Status before exit";
  EXPECT_EQ(last->previous_state, isa_v2_STATE_HOLD);
}

INSTANTIATE_TEST_SUITE_P(ServiceProcess, StopSignal, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(sigabbrev_np(info.param));
                         });

}  // namespace
}  // namespace isa::test
